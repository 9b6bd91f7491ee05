# Levels of one harmonic (order) of the mesh frequency (docs/model.md §8, §9):
# single-sided peak amplitudes of the periodic response, mean removed, and
# the sound pressure levels at the casing.
# Directions: x = along the line of action, y = perpendicular to it;
# p = pinion, g = gear.

# Harmonic number n of the mesh frequency (1 = mesh frequency), dimensionless.
uint32 order
# Frequency of this harmonic, n times the mesh frequency, Hz.
float64 frequency_hz

# Sound pressure level of the x path, L_px = 20 log10(p_x,rms / 20 µPa), dB re 20 µPa (−inf for zero pressure).
float64 spl_px_db
# Sound pressure level of the y path, L_py, dB re 20 µPa.
float64 spl_py_db
# Lower end of the combined level, 10 log10(|p_x² − p_y²| / p_ref²), dB re 20 µPa.
float64 spl_min_db
# Upper end of the combined level, 10 log10((p_x² + p_y²) / p_ref²), dB re 20 µPa.
float64 spl_max_db

# Peak amplitude of the pinion mesh-point acceleration along the line of action, m/s².
float64 accel_px
# Peak amplitude of the pinion acceleration perpendicular to the line of action, m/s².
float64 accel_py
# Peak amplitude of the gear mesh-point acceleration along the line of action, m/s².
float64 accel_gx
# Peak amplitude of the gear acceleration perpendicular to the line of action, m/s².
float64 accel_gy

# Peak amplitude of the pinion bearing force along the line of action, N.
float64 bearing_force_px
# Peak amplitude of the pinion bearing force perpendicular to the line of action, N.
float64 bearing_force_py
# Peak amplitude of the gear bearing force along the line of action, N.
float64 bearing_force_gx
# Peak amplitude of the gear bearing force perpendicular to the line of action, N.
float64 bearing_force_gy

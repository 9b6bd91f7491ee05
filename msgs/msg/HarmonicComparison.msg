# A measured accelerometer stream against the virtual sensor's prediction at
# the mesh harmonics, from order tracking over the same window of whole pinion
# revolutions (docs/model.md §8). Levels are rms levels re 1 µm/s² (ISO 1683) of
# each harmonic's single-sided peak amplitude A: 20 log10(A / √2 / 1 µm/s²).

# Stamp: time at the end of the order-tracking window; frame_id: the gearbox frame.
std_msgs/Header header

# Mean pinion speed over the window, rpm.
float64 speed_rpm
# Mean pinion torque over the window, N·m.
float64 torque_nm
# Mesh frequency at the mean speed, Hz.
float64 mesh_frequency_hz
# Length of the order-tracking window, whole pinion revolutions, dimensionless.
uint32 revolutions
# Delay removed from the measured stream before comparing, s (positive = measured later).
float64 delay_s

# Harmonic number n of each entry (1 = mesh frequency), dimensionless; the arrays below have its length.
uint32[] order
# Measured rms level per harmonic, dB re 1 µm/s² (−inf for zero amplitude).
float64[] measured_db
# Predicted rms level per harmonic, dB re 1 µm/s².
float64[] predicted_db
# Difference measured − predicted per harmonic, dB.
float64[] difference_db
# RMS over the harmonics of difference_db, dB.
float64 rms_difference_db

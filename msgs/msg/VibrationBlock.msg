# A block of consecutive, equally spaced samples of the virtual sensor's
# outputs (docs/model.md §6): mesh-point accelerations, bearing forces and the
# dynamic transmission error. All arrays have the same length (the number of
# samples); sample k is at header.stamp + k / sample_rate_hz.
# Directions: x = along the line of action, y = perpendicular to it;
# p = pinion, g = gear.

# Stamp: time of the first sample; frame_id: the gearbox frame.
std_msgs/Header header

# Sample rate, Hz.
float64 sample_rate_hz
# Mesh phase at the first sample, mesh cycles (tooth passes since the start), dimensionless.
float64 mesh_phase
# Pinion speed used for this block, rpm.
float64 speed_rpm
# Pinion torque used for this block, N·m.
float64 torque_nm

# Pinion mesh-point acceleration along the line of action, a_px = ẍ_p + r_bp θ̈_p, m/s².
float64[] accel_px
# Pinion acceleration perpendicular to the line of action, a_py = ÿ_p, m/s².
float64[] accel_py
# Gear mesh-point acceleration along the line of action, a_gx = ẍ_g + r_bg θ̈_g, m/s².
float64[] accel_gx
# Gear acceleration perpendicular to the line of action, a_gy = ÿ_g, m/s².
float64[] accel_gy

# Pinion bearing force along the line of action, F = k x + c ẋ, N.
float64[] bearing_force_px
# Pinion bearing force perpendicular to the line of action, N.
float64[] bearing_force_py
# Gear bearing force along the line of action, N.
float64[] bearing_force_gx
# Gear bearing force perpendicular to the line of action, N.
float64[] bearing_force_gy

# Dynamic transmission error ξ_6 = ξ + x_p − x_g, µm.
float64[] dte_um

# Sound pressure levels and amplitudes at the mesh harmonics (docs/model.md §8, §9),
# from order tracking over a window of whole revolutions.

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

# One entry per mesh harmonic, order 1 first.
HarmonicLevel[] harmonics

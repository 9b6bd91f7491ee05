# Operating point of the pinion shaft (the driving shaft) of the gear pair.
# The gear is braked with T_g = T_p r_bg / r_bp (docs/model.md §6).

# Stamp: time at which the operating point applies; frame_id: the pinion shaft's frame.
std_msgs/Header header

# Pinion speed, rpm (revolutions per minute), positive in its direction of rotation.
float64 speed_rpm
# Pinion driving torque T_p, N·m.
float64 torque_nm

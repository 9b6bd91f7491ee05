rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: 1000000000
  starting_time:
    nanoseconds_since_epoch: 1767225600000000000
  message_count: 210
  topics_with_message_count:
  - topic_metadata:
      name: /gearnoise/parameters
      type: std_msgs/msg/String
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 1
          reliability: 1
          durability: 1
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 1
  - topic_metadata:
      name: /drive/shaft_state
      type: gearnoise_msgs/msg/ShaftState
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 1000
          reliability: 2
          durability: 2
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 101
  - topic_metadata:
      name: /joint_states
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 1000
          reliability: 2
          durability: 2
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 0
  - topic_metadata:
      name: /gear/surface_profile
      type: gearnoise_msgs/msg/SurfaceProfile
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 1
          reliability: 1
          durability: 1
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 1
  - topic_metadata:
      name: /gearnoise/vibration
      type: gearnoise_msgs/msg/VibrationBlock
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 100
          reliability: 1
          durability: 2
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 100
  - topic_metadata:
      name: /gearnoise/harmonics
      type: gearnoise_msgs/msg/HarmonicSpl
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 10
          reliability: 1
          durability: 2
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 7
  - topic_metadata:
      name: /diagnostics
      type: diagnostic_msgs/msg/DiagnosticArray
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 10
          reliability: 1
          durability: 2
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 0
  - topic_metadata:
      name: /parameter_events
      type: rcl_interfaces/msg/ParameterEvent
      serialization_format: cdr
      offered_qos_profiles: |
        - history: 1
          depth: 1000
          reliability: 1
          durability: 2
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: 1
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 0
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - runup_replayed_0.mcap
  files:
  - path: runup_replayed_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1767225600000000000
    duration:
      nanoseconds: 1000000000
    message_count: 210
  custom_data:
    gearnoise/parameters/acoustics.gamma_x_pa_per_g: '0.4'
    gearnoise/parameters/acoustics.gamma_y_pa_per_g: '0.2'
    gearnoise/parameters/acoustics.transfer_function_file: '""'
    gearnoise/parameters/analysis.contact_loss: 'false'
    gearnoise/parameters/analysis.damping: physical
    gearnoise/parameters/analysis.freeze: '[]'
    gearnoise/parameters/analysis.harmonics: '5'
    gearnoise/parameters/analysis.integrator: taylor
    gearnoise/parameters/analysis.max_step_us: '5.0'
    gearnoise/parameters/analysis.modal_damping_ratio: '0.05'
    gearnoise/parameters/analysis.model: 6dof-ltv
    gearnoise/parameters/analysis.steps_per_cycle: '256'
    gearnoise/parameters/bearings.damping_ratio: '0.05'
    gearnoise/parameters/bearings.gear.kx_mn_per_m: '6.9'
    gearnoise/parameters/bearings.gear.ky_mn_per_m: '6.9'
    gearnoise/parameters/bearings.pinion.kx_mn_per_m: '23.0'
    gearnoise/parameters/bearings.pinion.ky_mn_per_m: '11.5'
    gearnoise/parameters/compare.delay_s: '0.0'
    gearnoise/parameters/compare.measured_field: linear_acceleration.x
    gearnoise/parameters/compare.measured_topic: '""'
    gearnoise/parameters/compare.measured_type: sensor_msgs/msg/Imu
    gearnoise/parameters/compare.predicted_field: accel_px
    gearnoise/parameters/compare.sample_rate_hz: '0.0'
    gearnoise/parameters/compare.sensitivity: '1.0'
    gearnoise/parameters/compare.unit: m/s2
    gearnoise/parameters/excitation: undulation
    gearnoise/parameters/format_version: '1'
    gearnoise/parameters/friction.model: coulomb
    gearnoise/parameters/friction.mu0: '0.04'
    gearnoise/parameters/friction.roughness_um: '0.4'
    gearnoise/parameters/friction.smoothing_per_m: '2000.0'
    gearnoise/parameters/friction.viscosity_mpa_s: '15.0'
    gearnoise/parameters/gear.center_distance_mm: '88.9'
    gearnoise/parameters/gear.face_width_mm: '6.35'
    gearnoise/parameters/gear.gear.outside_diameter_mm: '94.95'
    gearnoise/parameters/gear.gear.root_diameter_mm: '79.73'
    gearnoise/parameters/gear.gear.teeth: '28'
    gearnoise/parameters/gear.module_mm: '3.175'
    gearnoise/parameters/gear.pinion.outside_diameter_mm: '94.95'
    gearnoise/parameters/gear.pinion.root_diameter_mm: '79.73'
    gearnoise/parameters/gear.pinion.teeth: '28'
    gearnoise/parameters/gear.poisson_ratio: '0.3'
    gearnoise/parameters/gear.pressure_angle_deg: '20.0'
    gearnoise/parameters/gear.tip_relief.amount_um: '0.0'
    gearnoise/parameters/gear.tip_relief.start_roll_angle_deg: '25.0'
    gearnoise/parameters/gear.youngs_modulus_gpa: '206.9'
    gearnoise/parameters/inertia.gear.mass_kg: '0.32'
    gearnoise/parameters/inertia.gear.polar_inertia_kg_m2: '0.000371'
    gearnoise/parameters/inertia.pinion.mass_kg: '0.32'
    gearnoise/parameters/inertia.pinion.polar_inertia_kg_m2: '0.000371'
    gearnoise/parameters/live.address: 127.0.0.1
    gearnoise/parameters/live.enabled: 'false'
    gearnoise/parameters/live.port: '8765'
    gearnoise/parameters/mesh.damping_ratio: '0.05'
    gearnoise/parameters/mesh.stiffness.double_to_single_ratio: '1.5'
    gearnoise/parameters/mesh.stiffness.mean_mn_per_m: '64.2'
    gearnoise/parameters/mesh.stiffness.model: simplified
    gearnoise/parameters/mesh.stiffness.ramp_width: '0.02'
    gearnoise/parameters/mesh.stiffness.table_file: '""'
    gearnoise/parameters/node.block_duration_ms: '10.0'
    gearnoise/parameters/node.harmonics_rate_hz: '10.0'
    gearnoise/parameters/node.input_timeout_s: '0.5'
    gearnoise/parameters/node.interpolation: hold
    gearnoise/parameters/node.joint_name: pinion_shaft
    gearnoise/parameters/node.max_speed_rpm: '20000.0'
    gearnoise/parameters/node.max_stamp_skew_s: '1.0'
    gearnoise/parameters/node.max_torque_nm: '10000.0'
    gearnoise/parameters/node.min_torque_nm: '0.0'
    gearnoise/parameters/node.order_revolutions: '10'
    gearnoise/parameters/node.sample_rate_hz: '25600.0'
    gearnoise/parameters/operating.speed_rpm: '4875.0'
    gearnoise/parameters/operating.torque_nm: '22.6'
    gearnoise/parameters/record.compression: zstd
    gearnoise/parameters/record.dir: '""'
    gearnoise/parameters/record.flush_interval_s: '1.0'
    gearnoise/parameters/record.split_duration_s: '0.0'
    gearnoise/parameters/record.split_size_mb: '0.0'
    gearnoise/parameters/undulation.gear.amplitude_um: '1.0'
    gearnoise/parameters/undulation.gear.coordinate: arc
    gearnoise/parameters/undulation.gear.harmonic: '1'
    gearnoise/parameters/undulation.gear.heights_um: '[]'
    gearnoise/parameters/undulation.gear.kind: smooth
    gearnoise/parameters/undulation.gear.phase_distribution: uniform
    gearnoise/parameters/undulation.gear.phase_rad: '0.5'
    gearnoise/parameters/undulation.gear.phases_rad: '[]'
    gearnoise/parameters/undulation.gear.seed: '1'
    gearnoise/parameters/undulation.gear.trace_file: '""'
    gearnoise/parameters/undulation.gear.wavenumber_per_m: '800.0'
    gearnoise/parameters/undulation.pinion.amplitude_um: '1.0'
    gearnoise/parameters/undulation.pinion.coordinate: arc
    gearnoise/parameters/undulation.pinion.harmonic: '1'
    gearnoise/parameters/undulation.pinion.heights_um: '[]'
    gearnoise/parameters/undulation.pinion.kind: smooth
    gearnoise/parameters/undulation.pinion.phase_distribution: uniform
    gearnoise/parameters/undulation.pinion.phase_rad: '0.5'
    gearnoise/parameters/undulation.pinion.phases_rad: '[]'
    gearnoise/parameters/undulation.pinion.seed: '1'
    gearnoise/parameters/undulation.pinion.trace_file: '""'
    gearnoise/parameters/undulation.pinion.wavenumber_per_m: '800.0'
    gearnoise/parameters/use_sim_time: 'false'
  ros_distro: jazzy

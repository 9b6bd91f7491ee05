rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: 1000000000
  starting_time:
    nanoseconds_since_epoch: 1767225600000000000
  message_count: 209
  topics_with_message_count:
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
    message_count: 209
  custom_data: {}
  ros_distro: jazzy

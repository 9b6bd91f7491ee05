//! The node's topics: default names and the QoS chosen for each (docs/node.md).
//!
//! The same names and QoS are used by the live node, by the recorder (they end
//! up in the bag's channel metadata and `metadata.yaml`) and by replay, so a
//! replayed bag looks like a live one.

/// Names of every topic the node reads or writes (after remapping).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicNames {
    /// `gearnoise_msgs/msg/ShaftState` input.
    pub shaft_state: String,
    /// `sensor_msgs/msg/JointState` input (the joint `node.joint_name`).
    pub joint_states: String,
    /// `gearnoise_msgs/msg/SurfaceProfile` input (transient-local).
    pub surface_profile: String,
    /// `gearnoise_msgs/msg/VibrationBlock` output.
    pub vibration: String,
    /// `gearnoise_msgs/msg/HarmonicSpl` output.
    pub harmonics: String,
    /// `gearnoise_msgs/msg/HarmonicComparison` output (with `compare.measured_topic`).
    pub comparison: String,
    /// `diagnostic_msgs/msg/DiagnosticArray` output.
    pub diagnostics: String,
    /// `rosgraph_msgs/msg/Clock` input when `use_sim_time` is true.
    pub clock: String,
    /// `rcl_interfaces/msg/ParameterEvent`s of the node's live parameter
    /// changes (recorded, so that a replay applies them).
    pub parameter_events: String,
}

impl Default for TopicNames {
    fn default() -> Self {
        TopicNames {
            shaft_state: "/drive/shaft_state".into(),
            joint_states: "/joint_states".into(),
            surface_profile: "/gear/surface_profile".into(),
            vibration: "/gearnoise/vibration".into(),
            harmonics: "/gearnoise/harmonics".into(),
            comparison: "/gearnoise/harmonic_comparison".into(),
            diagnostics: "/diagnostics".into(),
            clock: "/clock".into(),
            parameter_events: "/parameter_events".into(),
        }
    }
}

/// The QoS of one topic: reliability, durability and a keep-last history depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TopicQos {
    /// Reliable (true) or best effort.
    pub reliable: bool,
    /// Transient local (late joiners get the last `depth` samples) or volatile.
    pub transient_local: bool,
    /// Keep-last history depth, samples.
    pub depth: usize,
}

impl TopicQos {
    /// The `offered_qos_profiles` text of rosbag2 (a YAML list of one profile,
    /// enums as rosbag2 writes them: history 1 = keep last, reliability
    /// 1 = reliable / 2 = best effort, durability 1 = transient local /
    /// 2 = volatile, liveliness 1 = automatic, infinite durations).
    pub fn rosbag2_yaml(&self) -> String {
        const INFINITE: &str = "\n    sec: 9223372036\n    nsec: 854775807";
        format!(
            "- history: 1\n  depth: {}\n  reliability: {}\n  durability: {}\n  deadline:{INFINITE}\n  \
             lifespan:{INFINITE}\n  liveliness: 1\n  liveliness_lease_duration:{INFINITE}\n  \
             avoid_ros_namespace_conventions: false\n",
            self.depth,
            if self.reliable { 1 } else { 2 },
            if self.transient_local { 1 } else { 2 },
        )
    }
}

/// Shaft speed/torque input: best effort, so that both reliable and
/// best-effort rig publishers match; 1000 samples absorb a 100 ms stall at 10 kHz.
pub fn shaft_state_qos() -> TopicQos {
    TopicQos {
        reliable: false,
        transient_local: false,
        depth: 1000,
    }
}

/// `JointState` input: as the shaft state.
pub fn joint_states_qos() -> TopicQos {
    shaft_state_qos()
}

/// Surface profile input: reliable and transient local, so a late-starting
/// node gets the current profile (the publisher must be transient local too).
pub fn surface_profile_qos() -> TopicQos {
    TopicQos {
        reliable: true,
        transient_local: true,
        depth: 1,
    }
}

/// Vibration blocks (100 per second by default): reliable, 1 s of history.
pub fn vibration_qos() -> TopicQos {
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 100,
    }
}

/// Harmonic levels (10 per second by default): reliable, 1 s of history.
pub fn harmonics_qos() -> TopicQos {
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 10,
    }
}

/// Measured accelerometer input of the live comparison: best effort, so that both
/// reliable and best-effort rig publishers match; 1000 samples absorb a 100 ms stall of a
/// 10 kHz Imu stream.
pub fn measured_qos() -> TopicQos {
    shaft_state_qos()
}

/// HarmonicComparison output: as HarmonicSpl.
pub fn comparison_qos() -> TopicQos {
    harmonics_qos()
}

/// Diagnostics (about 1 per second): reliable.
pub fn diagnostics_qos() -> TopicQos {
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 10,
    }
}

/// Parameter events: reliable, volatile, 1000 deep (as ROS 2 nodes offer
/// `/parameter_events`).
pub fn parameter_events_qos() -> TopicQos {
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 1000,
    }
}

/// `/clock` in simulation: best effort, only the latest matters.
pub fn clock_qos() -> TopicQos {
    TopicQos {
        reliable: false,
        transient_local: false,
        depth: 10,
    }
}

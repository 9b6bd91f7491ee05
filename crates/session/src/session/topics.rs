//! The node's topics, in one table: each topic's default name, message type and QoS
//! (docs/node.md).
//!
//! The live node, its test peer (`gearnoise probe`), `gearnoise play`, the recorder
//! (the bag's channel metadata and `metadata.yaml`) and replay all take their topics
//! from here, so a replayed bag looks like a live one and a publisher never offers a QoS
//! the node's reader does not match.

use std::marker::PhantomData;

use crate::messages::{
    Clock, DiagnosticArray, HarmonicComparison, HarmonicSpl, JointState, ParameterEvent,
    RosMessage, ShaftState, StringMsg, SurfaceProfile, VibrationBlock,
};

/// One topic of the node: its default name (before remapping), its message type `M` and
/// its QoS. A reader, writer or recorded channel made from it cannot pair a name with the
/// wrong type or QoS.
#[derive(Debug)]
pub struct Topic<M> {
    /// Default name, before `--ros-args` remaps.
    pub default_name: &'static str,
    /// QoS of the node's reader or writer (and of the matching publisher or recorder).
    pub qos: TopicQos,
    message: PhantomData<fn() -> M>,
}

impl<M> Topic<M> {
    const fn new(default_name: &'static str, qos: TopicQos) -> Self {
        Topic {
            default_name,
            qos,
            message: PhantomData,
        }
    }
}

impl<M: RosMessage> Topic<M> {
    /// The message type, `pkg/msg/Type`.
    pub fn type_name(&self) -> String {
        M::TYPE.ros2_name()
    }
}

/// Shaft speed/torque input: best effort, so that both reliable and best-effort rig
/// publishers match; 1000 samples absorb a 100 ms stall at 10 kHz.
pub const SHAFT_STATE: Topic<ShaftState> = Topic::new(
    "/drive/shaft_state",
    TopicQos {
        reliable: false,
        transient_local: false,
        depth: 1000,
    },
);
/// `sensor_msgs/msg/JointState` input (the joint `node.joint_name`): QoS as the shaft
/// state.
pub const JOINT_STATES: Topic<JointState> = Topic::new("/joint_states", SHAFT_STATE.qos);
/// Surface profile input: reliable and transient local, so a late-starting node gets the
/// current profile (the publisher must be transient local too).
pub const SURFACE_PROFILE: Topic<SurfaceProfile> = Topic::new(
    "/gear/surface_profile",
    TopicQos {
        reliable: true,
        transient_local: true,
        depth: 1,
    },
);
/// Vibration blocks output (100 per second by default): reliable, 1 s of history.
pub const VIBRATION: Topic<VibrationBlock> = Topic::new(
    "/gearnoise/vibration",
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 100,
    },
);
/// Harmonic levels output (10 per second by default): reliable, 1 s of history.
pub const HARMONICS: Topic<HarmonicSpl> = Topic::new(
    "/gearnoise/harmonics",
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 10,
    },
);
/// The live comparison's output (with `compare.measured_topic`): QoS as the harmonics.
pub const COMPARISON: Topic<HarmonicComparison> =
    Topic::new("/gearnoise/harmonic_comparison", HARMONICS.qos);
/// Diagnostics output (about 1 per second): reliable.
pub const DIAGNOSTICS: Topic<DiagnosticArray> = Topic::new(
    "/diagnostics",
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 10,
    },
);
/// `/clock` input when `use_sim_time` is true: best effort, only the latest matters.
pub const CLOCK: Topic<Clock> = Topic::new(
    "/clock",
    TopicQos {
        reliable: false,
        transient_local: false,
        depth: 10,
    },
);
/// The node's live parameter changes (recorded, so that a replay applies them):
/// reliable, volatile, 1000 deep (as ROS 2 nodes offer `/parameter_events`).
pub const PARAMETER_EVENTS: Topic<ParameterEvent> = Topic::new(
    "/parameter_events",
    TopicQos {
        reliable: true,
        transient_local: false,
        depth: 1000,
    },
);
/// The recording's copy of the parameter set (`std_msgs/msg/String`, YAML; the bag's
/// `gearnoise/parameters` metadata record in a message): reliable, transient local,
/// depth 1 (one state, for late joiners, as a latched topic).
pub const PARAMETERS: Topic<StringMsg> = Topic::new(
    "/gearnoise/parameters",
    TopicQos {
        reliable: true,
        transient_local: true,
        depth: 1,
    },
);
/// QoS of the measured accelerometer input of the live comparison (its name and type are
/// the `compare.measured_*` parameters): best effort, so that both reliable and
/// best-effort rig publishers match; 1000 samples absorb a 100 ms stall of a 10 kHz Imu
/// stream.
pub const MEASURED_QOS: TopicQos = SHAFT_STATE.qos;

/// Names of every topic the node reads or writes (after remapping).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicNames {
    /// [`SHAFT_STATE`] input.
    pub shaft_state: String,
    /// [`JOINT_STATES`] input.
    pub joint_states: String,
    /// [`SURFACE_PROFILE`] input.
    pub surface_profile: String,
    /// [`VIBRATION`] output.
    pub vibration: String,
    /// [`HARMONICS`] output.
    pub harmonics: String,
    /// [`COMPARISON`] output.
    pub comparison: String,
    /// [`DIAGNOSTICS`] output.
    pub diagnostics: String,
    /// [`CLOCK`] input.
    pub clock: String,
    /// [`PARAMETER_EVENTS`], recorded.
    pub parameter_events: String,
}

impl Default for TopicNames {
    /// The default names of the table.
    fn default() -> Self {
        TopicNames {
            shaft_state: SHAFT_STATE.default_name.into(),
            joint_states: JOINT_STATES.default_name.into(),
            surface_profile: SURFACE_PROFILE.default_name.into(),
            vibration: VIBRATION.default_name.into(),
            harmonics: HARMONICS.default_name.into(),
            comparison: COMPARISON.default_name.into(),
            diagnostics: DIAGNOSTICS.default_name.into(),
            clock: CLOCK.default_name.into(),
            parameter_events: PARAMETER_EVENTS.default_name.into(),
        }
    }
}

impl TopicNames {
    /// Every name passed through `f` (e.g. the `--ros-args` remaps).
    pub fn map(&self, f: impl Fn(&str) -> String) -> TopicNames {
        TopicNames {
            shaft_state: f(&self.shaft_state),
            joint_states: f(&self.joint_states),
            surface_profile: f(&self.surface_profile),
            vibration: f(&self.vibration),
            harmonics: f(&self.harmonics),
            comparison: f(&self.comparison),
            diagnostics: f(&self.diagnostics),
            clock: f(&self.clock),
            parameter_events: f(&self.parameter_events),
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

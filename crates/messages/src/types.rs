//! Serde mirrors of the `gearnoise_msgs` messages (`msgs/msg/*.msg`) and of
//! the standard ROS 2 types the node uses (`msgs/standard/`). CDR is
//! positional: the field order of every struct is the order of its `.msg`
//! file, and each Rust type has the width of its ROS type (`uint8`/`byte` =
//! `u8`, `uint32` = `u32`, `float64` = `f64`, `T[]` = `Vec<T>`, ...).
//! `tests/messages.rs` checks both against the parsed `.msg` files.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The ROS name of a message type, `package/msg/Type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RosTypeName {
    /// ROS package, e.g. `gearnoise_msgs`.
    pub package: &'static str,
    /// Type within the package, e.g. `ShaftState`.
    pub name: &'static str,
}

impl RosTypeName {
    /// A type `package/msg/name`.
    pub const fn new(package: &'static str, name: &'static str) -> Self {
        RosTypeName { package, name }
    }

    /// The ros2-client name (on DDS: `package::msg::dds_::name_`).
    #[cfg(feature = "dds")]
    pub fn message_type_name(&self) -> ros2_client::MessageTypeName {
        ros2_client::MessageTypeName::new(self.package, self.name)
    }

    /// `package/msg/Type`, the MCAP schema name of a `ros2msg` schema.
    pub fn ros2_name(&self) -> String {
        format!("{}/msg/{}", self.package, self.name)
    }

    /// `package/Type`, as in `.msg` files and the `MSG:` lines of schema texts.
    pub fn short_name(&self) -> String {
        format!("{}/{}", self.package, self.name)
    }
}

impl std::fmt::Display for RosTypeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/msg/{}", self.package, self.name)
    }
}

/// The package of the sensor's own messages.
pub const GEARNOISE_MSGS: &str = "gearnoise_msgs";
/// `gearnoise_msgs/msg/ShaftState`.
pub const SHAFT_STATE: RosTypeName = RosTypeName::new(GEARNOISE_MSGS, "ShaftState");
/// `gearnoise_msgs/msg/SurfaceProfile`.
pub const SURFACE_PROFILE: RosTypeName = RosTypeName::new(GEARNOISE_MSGS, "SurfaceProfile");
/// `gearnoise_msgs/msg/VibrationBlock`.
pub const VIBRATION_BLOCK: RosTypeName = RosTypeName::new(GEARNOISE_MSGS, "VibrationBlock");
/// `gearnoise_msgs/msg/HarmonicLevel`.
pub const HARMONIC_LEVEL: RosTypeName = RosTypeName::new(GEARNOISE_MSGS, "HarmonicLevel");
/// `gearnoise_msgs/msg/HarmonicSpl`.
pub const HARMONIC_SPL: RosTypeName = RosTypeName::new(GEARNOISE_MSGS, "HarmonicSpl");
/// `gearnoise_msgs/msg/HarmonicComparison`.
pub const HARMONIC_COMPARISON: RosTypeName = RosTypeName::new(GEARNOISE_MSGS, "HarmonicComparison");
/// `builtin_interfaces/msg/Time`.
pub const TIME: RosTypeName = RosTypeName::new("builtin_interfaces", "Time");
/// `std_msgs/msg/Header`.
pub const HEADER: RosTypeName = RosTypeName::new("std_msgs", "Header");
/// `sensor_msgs/msg/JointState`.
pub const JOINT_STATE: RosTypeName = RosTypeName::new("sensor_msgs", "JointState");
/// `rosgraph_msgs/msg/Clock`.
pub const CLOCK: RosTypeName = RosTypeName::new("rosgraph_msgs", "Clock");
/// `diagnostic_msgs/msg/DiagnosticArray`.
pub const DIAGNOSTIC_ARRAY: RosTypeName = RosTypeName::new("diagnostic_msgs", "DiagnosticArray");
/// `diagnostic_msgs/msg/DiagnosticStatus`.
pub const DIAGNOSTIC_STATUS: RosTypeName = RosTypeName::new("diagnostic_msgs", "DiagnosticStatus");
/// `diagnostic_msgs/msg/KeyValue`.
pub const KEY_VALUE: RosTypeName = RosTypeName::new("diagnostic_msgs", "KeyValue");

/// `sensor_msgs/msg/Imu`.
pub const IMU: RosTypeName = RosTypeName::new("sensor_msgs", "Imu");
/// `geometry_msgs/msg/Vector3`.
pub const VECTOR3: RosTypeName = RosTypeName::new("geometry_msgs", "Vector3");
/// `geometry_msgs/msg/Quaternion`.
pub const QUATERNION: RosTypeName = RosTypeName::new("geometry_msgs", "Quaternion");
/// `geometry_msgs/msg/Accel`.
pub const ACCEL: RosTypeName = RosTypeName::new("geometry_msgs", "Accel");
/// `geometry_msgs/msg/AccelStamped`.
pub const ACCEL_STAMPED: RosTypeName = RosTypeName::new("geometry_msgs", "AccelStamped");
/// `std_msgs/msg/Float64MultiArray`.
pub const FLOAT64_MULTI_ARRAY: RosTypeName = RosTypeName::new("std_msgs", "Float64MultiArray");
/// `std_msgs/msg/MultiArrayLayout`.
pub const MULTI_ARRAY_LAYOUT: RosTypeName = RosTypeName::new("std_msgs", "MultiArrayLayout");
/// `std_msgs/msg/MultiArrayDimension`.
pub const MULTI_ARRAY_DIMENSION: RosTypeName = RosTypeName::new("std_msgs", "MultiArrayDimension");
/// `std_msgs/msg/String`.
pub const STRING: RosTypeName = RosTypeName::new("std_msgs", "String");

/// The messages of `gearnoise_msgs`, in the order of its CMakeLists.txt.
pub const GEARNOISE_TYPES: [RosTypeName; 6] = [
    SHAFT_STATE,
    SURFACE_PROFILE,
    VIBRATION_BLOCK,
    HARMONIC_LEVEL,
    HARMONIC_SPL,
    HARMONIC_COMPARISON,
];
/// The standard types mirrored here (their definitions are in `msgs/standard/`).
pub const STANDARD_TYPES: [RosTypeName; 19] = [
    TIME,
    HEADER,
    JOINT_STATE,
    CLOCK,
    DIAGNOSTIC_ARRAY,
    DIAGNOSTIC_STATUS,
    KEY_VALUE,
    IMU,
    VECTOR3,
    QUATERNION,
    ACCEL,
    ACCEL_STAMPED,
    FLOAT64_MULTI_ARRAY,
    MULTI_ARRAY_LAYOUT,
    MULTI_ARRAY_DIMENSION,
    STRING,
    super::parameter_event::PARAMETER_EVENT,
    super::parameter_event::PARAMETER,
    super::parameter_event::PARAMETER_VALUE,
];

/// A message type with its ROS name, (de)serialisable as CDR. With the `dds`
/// feature every one also implements `ros2_client::Message`.
pub trait RosMessage: Serialize + DeserializeOwned {
    /// The ROS type of this Rust type.
    const TYPE: RosTypeName;
}

macro_rules! ros_message {
    ($($ty:ty => $name:expr),* $(,)?) => {
        $(
            #[cfg(feature = "dds")]
            impl ros2_client::Message for $ty {}
            impl RosMessage for $ty {
                const TYPE: RosTypeName = $name;
            }
        )*
    };
}

ros_message! {
    Time => TIME,
    Header => HEADER,
    ShaftState => SHAFT_STATE,
    SurfaceProfile => SURFACE_PROFILE,
    VibrationBlock => VIBRATION_BLOCK,
    HarmonicLevel => HARMONIC_LEVEL,
    HarmonicSpl => HARMONIC_SPL,
    HarmonicComparison => HARMONIC_COMPARISON,
    JointState => JOINT_STATE,
    Clock => CLOCK,
    DiagnosticArray => DIAGNOSTIC_ARRAY,
    DiagnosticStatus => DIAGNOSTIC_STATUS,
    KeyValue => KEY_VALUE,
    Imu => IMU,
    Vector3 => VECTOR3,
    Quaternion => QUATERNION,
    Accel => ACCEL,
    AccelStamped => ACCEL_STAMPED,
    Float64MultiArray => FLOAT64_MULTI_ARRAY,
    MultiArrayLayout => MULTI_ARRAY_LAYOUT,
    MultiArrayDimension => MULTI_ARRAY_DIMENSION,
    StringMsg => STRING,
}

/// `builtin_interfaces/Time`: seconds and nanoseconds (of the ROS clock,
/// since the Unix epoch or since the start of a simulation).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
pub struct Time {
    /// Whole seconds, s.
    pub sec: i32,
    /// Nanoseconds within the second, ns, in [0, 1e9).
    pub nanosec: u32,
}

impl Time {
    /// The time `nanos` ns, saturated to the i32 range of seconds.
    pub fn from_nanos(nanos: i64) -> Self {
        let sec = nanos.div_euclid(1_000_000_000);
        let nanosec = nanos.rem_euclid(1_000_000_000) as u32;
        match i32::try_from(sec) {
            Ok(sec) => Time { sec, nanosec },
            Err(_) if sec < 0 => Time {
                sec: i32::MIN,
                nanosec: 0,
            },
            Err(_) => Time {
                sec: i32::MAX,
                nanosec: 999_999_999,
            },
        }
    }

    /// The time in ns.
    pub fn as_nanos(&self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// The time `secs` s, rounded to the nanosecond (saturated; NaN gives 0).
    pub fn from_secs_f64(secs: f64) -> Self {
        // `as` saturates and maps NaN to 0.
        Self::from_nanos((secs * 1e9).round() as i64)
    }

    /// The time in s.
    pub fn as_secs_f64(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

#[cfg(feature = "dds")]
impl From<ros2_client::builtin_interfaces::Time> for Time {
    fn from(t: ros2_client::builtin_interfaces::Time) -> Self {
        Time::from_nanos(t.to_nanos())
    }
}

#[cfg(feature = "dds")]
impl From<Time> for ros2_client::builtin_interfaces::Time {
    fn from(t: Time) -> Self {
        ros2_client::builtin_interfaces::Time::from_nanos(t.as_nanos())
    }
}

/// `std_msgs/Header`: stamp and coordinate frame of stamped data.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Time stamp.
    pub stamp: Time,
    /// Frame the data is expressed in (empty = none).
    pub frame_id: String,
}

impl Header {
    /// A header at `stamp` in `frame_id`.
    pub fn new(stamp: Time, frame_id: impl Into<String>) -> Self {
        Header {
            stamp,
            frame_id: frame_id.into(),
        }
    }
}

/// `gearnoise_msgs/ShaftState`: the pinion shaft's operating point.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ShaftState {
    /// Stamp at which the operating point applies; the pinion shaft's frame.
    pub header: Header,
    /// Pinion speed, rpm, positive in its direction of rotation.
    pub speed_rpm: f64,
    /// Pinion driving torque T_p, N·m.
    pub torque_nm: f64,
}

/// `gearnoise_msgs/SurfaceProfile`: the tooth surface undulation of one gear
/// (docs/model.md §4; the `undulation.<gear>.*` parameters, with the measured
/// traces inline instead of `trace_file`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SurfaceProfile {
    /// Stamp from which the profile applies; the gear's frame.
    pub header: Header,
    /// Which gear: [`SurfaceProfile::PINION`] or [`SurfaceProfile::GEAR`].
    pub gear: u8,
    /// Undulation kind: smooth, sinusoidal, periodic, random_phase, random_height or measured.
    pub kind: String,
    /// Amplitude H, µm (the mean height for random_height).
    pub amplitude_um: f64,
    /// Mesh harmonic N of a sinusoidal undulation (dimensionless).
    pub harmonic: u32,
    /// Wavenumber κ/2π, 1/m (cycles per metre).
    pub wavenumber_per_m: f64,
    /// Profile coordinate ζ: arc or roll.
    pub coordinate: String,
    /// Phase φ, rad.
    pub phase_rad: f64,
    /// Distribution of the random_phase phases: uniform, exponential, chi_square, poisson or rayleigh.
    pub phase_distribution: String,
    /// Seed of the portable random generator (dimensionless).
    pub seed: u64,
    /// Explicit per-tooth phases φ_j, rad, tooth 0 first (empty = from the seed).
    pub phases_rad: Vec<f64>,
    /// Explicit per-tooth heights H_j, µm, tooth 0 first (empty = from the seed).
    pub heights_um: Vec<f64>,
    /// Measured traces: tooth index 0..z−1 of each point (same length as the other trace arrays).
    pub trace_tooth: Vec<u32>,
    /// Measured traces: profile coordinate ζ of each point, mm.
    pub trace_coordinate_mm: Vec<f64>,
    /// Measured traces: deviation h of each point, µm, positive = material added.
    pub trace_deviation_um: Vec<f64>,
}

impl SurfaceProfile {
    /// Value of [`SurfaceProfile::gear`] for the pinion.
    pub const PINION: u8 = 0;
    /// Value of [`SurfaceProfile::gear`] for the gear.
    pub const GEAR: u8 = 1;
}

/// `gearnoise_msgs/VibrationBlock`: consecutive equally spaced samples of the
/// sensor outputs (docs/model.md §6); all arrays have the block's sample count.
/// x = along the line of action, y = perpendicular; p = pinion, g = gear.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VibrationBlock {
    /// Stamp of the first sample; the gearbox frame.
    pub header: Header,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Mesh phase at the first sample, mesh cycles.
    pub mesh_phase: f64,
    /// Pinion speed used, rpm.
    pub speed_rpm: f64,
    /// Pinion torque used, N·m.
    pub torque_nm: f64,
    /// Pinion mesh-point acceleration a_px, m/s².
    pub accel_px: Vec<f64>,
    /// Pinion acceleration a_py, m/s².
    pub accel_py: Vec<f64>,
    /// Gear mesh-point acceleration a_gx, m/s².
    pub accel_gx: Vec<f64>,
    /// Gear acceleration a_gy, m/s².
    pub accel_gy: Vec<f64>,
    /// Pinion bearing force along the line of action, N.
    pub bearing_force_px: Vec<f64>,
    /// Pinion bearing force perpendicular to it, N.
    pub bearing_force_py: Vec<f64>,
    /// Gear bearing force along the line of action, N.
    pub bearing_force_gx: Vec<f64>,
    /// Gear bearing force perpendicular to it, N.
    pub bearing_force_gy: Vec<f64>,
    /// Dynamic transmission error ξ_6, µm.
    pub dte_um: Vec<f64>,
}

/// `gearnoise_msgs/HarmonicLevel`: one mesh harmonic's peak amplitudes
/// (docs/model.md §8) and sound pressure levels (§9).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct HarmonicLevel {
    /// Harmonic number n of the mesh frequency (1 = mesh frequency).
    pub order: u32,
    /// Frequency n·f_m, Hz.
    pub frequency_hz: f64,
    /// Level of the x path L_px, dB re 20 µPa (−inf for zero pressure).
    pub spl_px_db: f64,
    /// Level of the y path L_py, dB re 20 µPa.
    pub spl_py_db: f64,
    /// Lower end of the combined level over the unknown phase, dB re 20 µPa.
    pub spl_min_db: f64,
    /// Upper end of the combined level, dB re 20 µPa.
    pub spl_max_db: f64,
    /// Peak amplitude of a_px, m/s².
    pub accel_px: f64,
    /// Peak amplitude of a_py, m/s².
    pub accel_py: f64,
    /// Peak amplitude of a_gx, m/s².
    pub accel_gx: f64,
    /// Peak amplitude of a_gy, m/s².
    pub accel_gy: f64,
    /// Peak amplitude of the pinion bearing force along the line of action, N.
    pub bearing_force_px: f64,
    /// Peak amplitude of the pinion bearing force perpendicular to it, N.
    pub bearing_force_py: f64,
    /// Peak amplitude of the gear bearing force along the line of action, N.
    pub bearing_force_gx: f64,
    /// Peak amplitude of the gear bearing force perpendicular to it, N.
    pub bearing_force_gy: f64,
}

/// `gearnoise_msgs/HarmonicSpl`: levels at the mesh harmonics from order
/// tracking over whole pinion revolutions.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct HarmonicSpl {
    /// Stamp at the end of the window; the gearbox frame.
    pub header: Header,
    /// Mean pinion speed over the window, rpm.
    pub speed_rpm: f64,
    /// Mean pinion torque over the window, N·m.
    pub torque_nm: f64,
    /// Mesh frequency at the mean speed, Hz.
    pub mesh_frequency_hz: f64,
    /// Window length, whole pinion revolutions.
    pub revolutions: u32,
    /// One entry per mesh harmonic, order 1 first.
    pub harmonics: Vec<HarmonicLevel>,
}

/// `gearnoise_msgs/HarmonicComparison`: a measured stream against the
/// prediction at the mesh harmonics over one order-tracking window; rms
/// levels in dB re 1 µm/s² (ISO 1683) of the harmonics' peak amplitudes. The
/// four arrays have one entry per harmonic.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct HarmonicComparison {
    /// Stamp at the end of the window; the gearbox frame.
    pub header: Header,
    /// Mean pinion speed over the window, rpm.
    pub speed_rpm: f64,
    /// Mean pinion torque over the window, N·m.
    pub torque_nm: f64,
    /// Mesh frequency at the mean speed, Hz.
    pub mesh_frequency_hz: f64,
    /// Window length, whole pinion revolutions.
    pub revolutions: u32,
    /// Delay removed from the measured stream, s (positive = measured later).
    pub delay_s: f64,
    /// Harmonic number of each entry (1 = mesh frequency).
    pub order: Vec<u32>,
    /// Measured rms level per harmonic, dB re 1 µm/s².
    pub measured_db: Vec<f64>,
    /// Predicted rms level per harmonic, dB re 1 µm/s².
    pub predicted_db: Vec<f64>,
    /// measured − predicted per harmonic, dB.
    pub difference_db: Vec<f64>,
    /// RMS over the harmonics of `difference_db`, dB.
    pub rms_difference_db: f64,
}

/// `sensor_msgs/JointState`: named joints' position (rad), velocity (rad/s)
/// and effort (N·m); arrays empty or of the length of `name`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointState {
    /// Stamp and frame.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions, rad (m for prismatic joints).
    pub position: Vec<f64>,
    /// Velocities, rad/s (m/s for prismatic joints).
    pub velocity: Vec<f64>,
    /// Efforts, N·m (N for prismatic joints).
    pub effort: Vec<f64>,
}

/// `rosgraph_msgs/Clock`: the current (simulation) time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Clock {
    /// Current time.
    pub clock: Time,
}

/// `diagnostic_msgs/DiagnosticArray`: statuses of several components.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// Stamp of the report.
    pub header: Header,
    /// One status per component.
    pub status: Vec<DiagnosticStatus>,
}

/// `diagnostic_msgs/DiagnosticStatus`: the status of one component.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// Level (ROS `byte`): [`DiagnosticStatus::OK`], `WARN`, `ERROR` or `STALE`.
    pub level: u8,
    /// Name of the component or test.
    pub name: String,
    /// Human-readable status.
    pub message: String,
    /// Hardware identifier.
    pub hardware_id: String,
    /// Key/value pairs (values as text, units in the key or the value).
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    /// Level: fine.
    pub const OK: u8 = 0;
    /// Level: warning.
    pub const WARN: u8 = 1;
    /// Level: error.
    pub const ERROR: u8 = 2;
    /// Level: no recent data.
    pub const STALE: u8 = 3;
}

/// `diagnostic_msgs/KeyValue`: one labelled value.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct KeyValue {
    /// Label.
    pub key: String,
    /// Value as text.
    pub value: String,
}

impl KeyValue {
    /// A pair `key` = `value`.
    pub fn new(key: impl Into<String>, value: impl ToString) -> Self {
        KeyValue {
            key: key.into(),
            value: value.to_string(),
        }
    }
}

/// `geometry_msgs/Vector3`: a vector in free space.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// X component.
    pub x: f64,
    /// Y component.
    pub y: f64,
    /// Z component.
    pub z: f64,
}

/// `geometry_msgs/Quaternion`: an orientation (x, y, z, w).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Quaternion {
    /// X of the vector part.
    pub x: f64,
    /// Y of the vector part.
    pub y: f64,
    /// Z of the vector part.
    pub z: f64,
    /// Scalar part.
    pub w: f64,
}

/// `sensor_msgs/Imu`: orientation, angular velocity (rad/s) and linear
/// acceleration (m/s²) with their row-major 3×3 covariances.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp of the measurement; the sensor frame.
    pub header: Header,
    /// Orientation.
    pub orientation: Quaternion,
    /// Covariance of the orientation, row-major (−1 in element 0 = no estimate).
    pub orientation_covariance: [f64; 9],
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3,
    /// Covariance of the angular velocity, row-major.
    pub angular_velocity_covariance: [f64; 9],
    /// Linear acceleration, m/s².
    pub linear_acceleration: Vector3,
    /// Covariance of the linear acceleration, row-major.
    pub linear_acceleration_covariance: [f64; 9],
}

/// `geometry_msgs/Accel`: linear (m/s²) and angular (rad/s²) acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Accel {
    /// Linear acceleration, m/s².
    pub linear: Vector3,
    /// Angular acceleration, rad/s².
    pub angular: Vector3,
}

/// `geometry_msgs/AccelStamped`: an [`Accel`] with stamp and frame.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AccelStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The acceleration.
    pub accel: Accel,
}

/// `std_msgs/MultiArrayDimension`: one dimension of a multi-array layout.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// Label of the dimension.
    pub label: String,
    /// Size of the dimension, elements.
    pub size: u32,
    /// Stride of the dimension, elements.
    pub stride: u32,
}

/// `std_msgs/MultiArrayLayout`: the layout of a multi-array's data.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// The dimensions, outermost first.
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of the data.
    pub data_offset: u32,
}

/// `std_msgs/Float64MultiArray`: a block of numbers (no stamp, no rate).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64MultiArray {
    /// Layout of `data`.
    pub layout: MultiArrayLayout,
    /// The numbers.
    pub data: Vec<f64>,
}

/// `std_msgs/String`: one string (the recorded parameter set's YAML, on
/// `/gearnoise/parameters`).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}

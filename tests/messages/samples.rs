//! Sample values of every mirrored message (non-empty arrays, distinct
//! values) and the shape check of a serde value tree against a `.msg` spec.

use gearnoise::ros::msg_schema::{ArrayKind, BaseType, FieldType, MsgSpec, Primitive};
use gearnoise::ros::{
    Accel, AccelStamped, Float64MultiArray, Imu, MultiArrayDimension, MultiArrayLayout, Quaternion,
    Vector3,
};
use gearnoise::ros::{
    DiagnosticArray, DiagnosticStatus, HarmonicComparison, HarmonicLevel, HarmonicSpl, Header,
    JointState, KeyValue, MsgSet, Parameter, ParameterEvent, ParameterValue, ShaftState,
    SurfaceProfile, Time, Value, VibrationBlock,
};

pub fn set() -> &'static MsgSet {
    MsgSet::embedded().expect("the embedded definitions parse")
}

pub fn header(i: i32) -> Header {
    Header::new(
        Time {
            sec: 1_700_000_000 + i,
            nanosec: 123_456_789,
        },
        "gearbox",
    )
}

pub fn series(start: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| start + 0.25 * k as f64).collect()
}

pub fn harmonic_level(order: u32) -> HarmonicLevel {
    let o = f64::from(order);
    HarmonicLevel {
        order,
        frequency_hz: 1950.0 * o,
        spl_px_db: 85.0 - o,
        spl_py_db: if order == 2 {
            f64::NEG_INFINITY
        } else {
            80.0 - o
        },
        spl_min_db: 83.35 - o,
        spl_max_db: 86.19 - o,
        accel_px: 12.5 / o,
        accel_py: 3.25 / o,
        accel_gx: 10.0 / o,
        accel_gy: 2.5 / o,
        bearing_force_px: 120.0 / o,
        bearing_force_py: 15.0 / o,
        bearing_force_gx: 110.0 / o,
        bearing_force_gy: 14.0 / o,
    }
}

pub fn shaft_state() -> ShaftState {
    ShaftState {
        header: header(0),
        speed_rpm: 4875.0,
        torque_nm: 71.77,
    }
}

pub fn surface_profile() -> SurfaceProfile {
    SurfaceProfile {
        header: header(1),
        gear: SurfaceProfile::GEAR,
        kind: "measured".into(),
        amplitude_um: 1.5,
        harmonic: 3,
        wavenumber_per_m: 800.0,
        coordinate: "roll".into(),
        phase_rad: 0.5,
        phase_distribution: "rayleigh".into(),
        seed: 9_007_199_254_740_991,
        phases_rad: vec![0.1, 0.2, 0.3],
        heights_um: vec![1.25, 0.75],
        trace_tooth: vec![0, 0, 1, 1],
        trace_coordinate_mm: vec![0.0, 1.0, 0.0, 1.5],
        trace_deviation_um: vec![0.5, -0.5, 0.25, -0.25],
    }
}

pub fn vibration_block() -> VibrationBlock {
    VibrationBlock {
        header: header(2),
        sample_rate_hz: 51_200.0,
        mesh_phase: 1234.5,
        speed_rpm: 4875.0,
        torque_nm: 71.77,
        accel_px: series(1.0, 3),
        accel_py: series(2.0, 3),
        accel_gx: series(3.0, 3),
        accel_gy: series(4.0, 3),
        bearing_force_px: series(5.0, 3),
        bearing_force_py: series(6.0, 3),
        bearing_force_gx: series(7.0, 3),
        bearing_force_gy: series(8.0, 3),
        dte_um: series(-9.0, 3),
    }
}

pub fn harmonic_spl() -> HarmonicSpl {
    HarmonicSpl {
        header: header(3),
        speed_rpm: 4875.0,
        torque_nm: 71.77,
        mesh_frequency_hz: 1950.0,
        revolutions: 8,
        harmonics: (1..=3).map(harmonic_level).collect(),
    }
}

pub fn harmonic_comparison() -> HarmonicComparison {
    HarmonicComparison {
        header: header(5),
        speed_rpm: 3000.5,
        torque_nm: 45.2,
        mesh_frequency_hz: 1400.2,
        revolutions: 10,
        delay_s: -0.0125,
        order: vec![1, 2, 3],
        measured_db: vec![120.5, 110.25, f64::NEG_INFINITY],
        predicted_db: vec![119.0, 111.0, 95.5],
        difference_db: vec![1.5, -0.75, f64::NEG_INFINITY],
        rms_difference_db: 1.2,
    }
}

pub fn joint_state() -> JointState {
    JointState {
        header: header(4),
        name: vec!["pinion".into(), "gear".into()],
        position: vec![1.0, -0.5],
        velocity: vec![510.5, -340.3],
        effort: vec![71.77, -107.7],
    }
}

pub fn diagnostic_status(level: u8) -> DiagnosticStatus {
    DiagnosticStatus {
        level,
        name: format!("gearnoise: solver {level}"),
        message: "real time factor 1.8".into(),
        hardware_id: "virtual".into(),
        values: vec![
            KeyValue::new("rtf", 1.8),
            KeyValue::new("contact_loss", false),
        ],
    }
}

pub fn diagnostic_array() -> DiagnosticArray {
    DiagnosticArray {
        header: header(5),
        status: vec![
            diagnostic_status(DiagnosticStatus::OK),
            diagnostic_status(DiagnosticStatus::WARN),
        ],
    }
}

/// Whether a value has the width of primitive `p`.
pub fn primitive_matches(p: Primitive, v: &Value) -> bool {
    use Primitive::*;
    matches!(
        (p, v),
        (Bool, Value::Bool(_))
            | (Byte | Char | UInt8, Value::U8(_))
            | (Int8, Value::I8(_))
            | (Int16, Value::I16(_))
            | (UInt16, Value::U16(_))
            | (Int32, Value::I32(_))
            | (UInt32, Value::U32(_))
            | (Int64, Value::I64(_))
            | (UInt64, Value::U64(_))
            | (Float32, Value::F32(_))
            | (Float64, Value::F64(_))
    )
}

/// Field names and order of a struct value against `spec`, recursively.
pub fn check_shape(set: &MsgSet, spec: &MsgSpec, value: &Value, path: &str) {
    let Value::Struct(fields) = value else {
        panic!("{path}: {value:?} is not a struct ({})", spec.type_name);
    };
    let rust: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
    let msg: Vec<&str> = spec.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        rust, msg,
        "{path}: field names/order of the Rust type vs {}.msg",
        spec.type_name
    );
    for (field, (name, v)) in spec.fields.iter().zip(fields) {
        check_kind(set, &field.ty, v, &format!("{path}.{name}"));
    }
}

pub fn check_kind(set: &MsgSet, ty: &FieldType, v: &Value, path: &str) {
    let check_base = |v: &Value, path: &str| match &ty.base {
        BaseType::Primitive(p) => assert!(
            primitive_matches(*p, v),
            "{path}: {v:?} is not {}",
            p.name()
        ),
        BaseType::String(_) | BaseType::WString(_) => {
            assert!(
                matches!(v, Value::String(_)),
                "{path}: {v:?} is not a string"
            )
        }
        BaseType::Msg(t) => check_shape(set, set.get_name(t).expect("dependency defined"), v, path),
    };
    match ty.array {
        ArrayKind::Scalar => check_base(v, path),
        array => {
            let items = v
                .as_array()
                .unwrap_or_else(|| panic!("{path}: {v:?} is not an array"));
            if let ArrayKind::Fixed(n) = array {
                assert_eq!(items.len(), n, "{path}: fixed array length");
            }
            // An empty sample array would hide its element type.
            assert!(
                !items.is_empty(),
                "{path}: the sample needs a non-empty array"
            );
            for (k, item) in items.iter().enumerate() {
                check_base(item, &format!("{path}[{k}]"));
            }
        }
    }
}

pub fn vector3(i: f64) -> Vector3 {
    Vector3 {
        x: i,
        y: i + 0.5,
        z: i - 2.25,
    }
}

pub fn quaternion() -> Quaternion {
    Quaternion {
        x: 0.1,
        y: 0.2,
        z: 0.3,
        w: 0.9,
    }
}

fn covariance(start: f64) -> [f64; 9] {
    std::array::from_fn(|k| start + k as f64)
}

pub fn imu() -> Imu {
    Imu {
        header: header(3),
        orientation: quaternion(),
        orientation_covariance: covariance(1.0),
        angular_velocity: vector3(4.0),
        angular_velocity_covariance: covariance(10.0),
        linear_acceleration: vector3(-9.5),
        linear_acceleration_covariance: covariance(20.0),
    }
}

pub fn accel() -> Accel {
    Accel {
        linear: vector3(1.5),
        angular: vector3(-3.0),
    }
}

pub fn accel_stamped() -> AccelStamped {
    AccelStamped {
        header: header(4),
        accel: accel(),
    }
}

/// A double parameter value with every other field set too.
pub fn parameter_value(value: f64) -> ParameterValue {
    ParameterValue {
        bool_value: true,
        integer_value: -9,
        string_value: "s".into(),
        byte_array_value: vec![7, 8],
        bool_array_value: vec![true, false],
        integer_array_value: vec![-3],
        double_array_value: vec![1.0, -2.5],
        string_array_value: vec!["x".into()],
        ..ParameterValue::of(&gearnoise::config::Value::Float(value))
    }
}

pub fn parameter(name: &str, value: f64) -> Parameter {
    Parameter {
        name: name.into(),
        value: parameter_value(value),
    }
}

pub fn parameter_event() -> ParameterEvent {
    ParameterEvent {
        stamp: Time { sec: 5, nanosec: 6 },
        node: "/gearnoise".into(),
        new_parameters: vec![parameter("a", 1.0)],
        changed_parameters: vec![parameter("node.max_speed_rpm", 2500.0), parameter("b", 2.0)],
        deleted_parameters: vec![parameter("c", 0.5)],
    }
}

pub fn multi_array_dimension() -> MultiArrayDimension {
    MultiArrayDimension {
        label: "samples".into(),
        size: 3,
        stride: 3,
    }
}

pub fn multi_array_layout() -> MultiArrayLayout {
    MultiArrayLayout {
        dim: vec![multi_array_dimension()],
        data_offset: 1,
    }
}

pub fn float64_multi_array() -> Float64MultiArray {
    Float64MultiArray {
        layout: multi_array_layout(),
        data: series(-1.0, 4),
    }
}

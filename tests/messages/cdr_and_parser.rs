//! CDR layout and byte orders, rejected payloads, the `.msg` parser on a
//! fixture covering the syntax the interface package does not use, the
//! decoder on it, and the small helpers (type names, times, values).

use gearnoise::ros::cdr::Endian;
use gearnoise::ros::messages::{JOINT_STATE, SHAFT_STATE};
use gearnoise::ros::msg_schema::{
    ArrayKind, BaseType, FieldType, Primitive, TypeName, SCHEMA_SEPARATOR,
};
use gearnoise::ros::{
    decode_body, decode_payload, from_cdr_payload, to_cdr_payload, to_value, Clock,
    DiagnosticArray, HarmonicLevel, HarmonicSpl, Header, JointState, MsgSet, RosError, RosMessage,
    ShaftState, Time, Value, VibrationBlock, CDR_BE_HEADER,
};

use super::samples::{harmonic_spl, series, set, shaft_state, vibration_block};

#[test]
fn payloads_are_little_endian_cdr_aligned_to_the_body() {
    let clock = Clock {
        clock: Time { sec: 1, nanosec: 2 },
    };
    assert_eq!(
        to_cdr_payload(&clock).expect("payload"),
        [0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0]
    );
    // sec, nanosec, "ab" (length 3 with NUL) ends at body byte 15; the first
    // float64 is padded to body byte 16 (payload byte 20).
    let state = ShaftState {
        header: Header::new(Time { sec: 5, nanosec: 6 }, "ab"),
        speed_rpm: 1.5,
        torque_nm: -2.0,
    };
    let p = to_cdr_payload(&state).expect("payload");
    assert_eq!(p.len(), 4 + 32);
    assert_eq!(p[12..19], [3, 0, 0, 0, b'a', b'b', 0]);
    assert_eq!(p[19], 0, "padding");
    assert_eq!(p[20..28], 1.5f64.to_le_bytes());
    assert_eq!(p[28..36], (-2.0f64).to_le_bytes());
}

#[test]
fn big_endian_payloads_decode_too() {
    let sample = harmonic_spl();
    let mut payload = CDR_BE_HEADER.to_vec();
    payload.extend(cdr_encoding::to_vec::<_, byteorder::BigEndian>(&sample).expect("BE body"));
    let back: HarmonicSpl = from_cdr_payload(&payload).expect("typed BE decoding");
    assert_eq!(back, sample);
    let decoded = decode_payload(set(), "gearnoise_msgs/HarmonicSpl", &payload).expect("BE decode");
    assert_eq!(decoded, to_value(&sample).expect("value"));
}

#[test]
fn bad_payloads_are_rejected() {
    let name = "gearnoise_msgs/VibrationBlock";
    let good = to_cdr_payload(&vibration_block()).expect("payload");
    let truncated = &good[..good.len() - 1];
    assert!(matches!(
        decode_payload(set(), name, truncated),
        Err(RosError::Decode { .. })
    ));
    assert!(from_cdr_payload::<VibrationBlock>(truncated).is_err());
    for short in [&good[..0], &good[..3]] {
        assert!(matches!(
            decode_payload(set(), name, short),
            Err(RosError::Payload(_))
        ));
    }
    let mut xcdr2 = good.clone();
    xcdr2[1] = 0x07;
    assert!(matches!(
        from_cdr_payload::<VibrationBlock>(&xcdr2),
        Err(RosError::Payload(_))
    ));
    // Up to 3 bytes of padding may follow; more means a type mismatch.
    let mut padded = good.clone();
    padded.extend([0; 3]);
    assert!(decode_payload(set(), name, &padded).is_ok());
    assert!(from_cdr_payload::<VibrationBlock>(&padded).is_ok());
    padded.push(0);
    assert!(decode_payload(set(), name, &padded).is_err());
    assert!(from_cdr_payload::<VibrationBlock>(&padded).is_err());
    // A payload of one type does not decode as another.
    let state = to_cdr_payload(&shaft_state()).expect("payload");
    assert!(decode_payload(set(), "gearnoise_msgs/HarmonicLevel", &state).is_err());
    assert!(from_cdr_payload::<HarmonicLevel>(&state).is_err());
    assert!(matches!(
        decode_payload(set(), "gearnoise_msgs/Unknown", &state),
        Err(RosError::UnknownType(_))
    ));
    // A huge sequence count fails without allocating it.
    let mut huge = to_cdr_payload(&JointState::default()).expect("payload");
    let count_at = 4 + 12; // after the stamp and the empty frame_id (length 1 + NUL)
    huge[count_at..count_at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(decode_payload(set(), "sensor_msgs/JointState", &huge).is_err());
}

/// A test type covering fixed and bounded arrays, bounded strings, defaults,
/// same-package nesting and the narrow primitives.
const FIXTURE: &str = "\
# A fixture.
int16[3] fixed      # trailing comment
string<=8 short_text
float32[<=4] bounded
bool flag true
string label \"a # not a comment\"
Inner inner
test_msgs/msg/Inner[] inners
int8 small
uint16 medium
int64 big
char letter
uint8 SEVEN=7
string TEXT=\"x#y\"
";

#[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq, Default)]
struct Fixture {
    fixed: [i16; 3],
    short_text: String,
    bounded: Vec<f32>,
    flag: bool,
    label: String,
    inner: Inner,
    inners: Vec<Inner>,
    small: i8,
    medium: u16,
    big: i64,
    letter: u8,
}

#[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq, Default, Clone)]
struct Inner {
    w: Vec<u16>,
    b: u8,
}

fn fixture_set() -> MsgSet {
    let mut set = MsgSet::new();
    set.add("test_msgs/Fixture", FIXTURE)
        .expect("fixture parses");
    set.add("test_msgs/msg/Inner", "wstring<=16 w\nbyte b\n")
        .expect("inner parses");
    set.add("test_msgs/Empty", "# nothing\n")
        .expect("empty parses");
    set
}

#[test]
fn parser_reads_arrays_bounds_defaults_constants_and_comments() {
    let set = fixture_set();
    let spec = set.get("test_msgs/Fixture").expect("fixture");
    let ty = |n: &str| spec.field(n).expect("field").ty.clone();
    let prim = |p, array| FieldType {
        base: BaseType::Primitive(p),
        array,
    };
    assert_eq!(ty("fixed"), prim(Primitive::Int16, ArrayKind::Fixed(3)));
    assert_eq!(ty("short_text").base, BaseType::String(Some(8)));
    assert_eq!(
        ty("bounded"),
        prim(Primitive::Float32, ArrayKind::Bounded(4))
    );
    let inner = TypeName::parse("test_msgs/Inner").expect("name");
    assert_eq!(ty("inner").base, BaseType::Msg(inner.clone()));
    assert_eq!(
        ty("inners"),
        FieldType {
            base: BaseType::Msg(inner.clone()),
            array: ArrayKind::Unbounded
        }
    );
    assert_eq!(
        spec.field("flag").expect("flag").default.as_deref(),
        Some("true")
    );
    assert_eq!(
        spec.field("label").expect("label").default.as_deref(),
        Some("\"a # not a comment\"")
    );
    assert_eq!(
        spec.field("fixed").expect("fixed").comment,
        "A fixture.\ntrailing comment"
    );
    assert_eq!(spec.constant("SEVEN").expect("SEVEN").value, "7");
    assert_eq!(spec.constant("TEXT").expect("TEXT").value, "\"x#y\"");
    assert_eq!(spec.direct_dependencies(), [&inner]);
    assert_eq!(
        set.get("test_msgs/Inner").expect("inner").fields[0].ty.base,
        BaseType::WString(Some(16))
    );
    let schema = set.ros2msg_schema("test_msgs/Fixture").expect("schema");
    assert!(schema.ends_with(&format!(
        "{SCHEMA_SEPARATOR}\nMSG: test_msgs/Inner\nwstring<=16 w\nbyte b\n"
    )));
}

#[test]
fn parser_errors_name_the_line_and_what_is_accepted() {
    let t = TypeName::parse("test_msgs/Bad").expect("name");
    let cases = [
        ("float63 x", 1, "unknown type"),
        ("float64 ok\nfloat64 BadName", 2, "field name"),
        ("float64 a\n\nint32 a", 3, "defined twice"),
        ("uint8 TOO_BIG=300", 1, "not a literal"),
        ("float64[] ARR=1", 1, "primitive or string scalars"),
        ("float64", 1, "accepted `TYPE name`"),
        ("int32[0] none", 1, "positive integer"),
        ("int32[2 open", 1, "must end with `]`"),
        ("uint8 lower=1", 1, "constant name"),
        ("bool flag maybe", 1, "not a literal"),
    ];
    for (text, line, why) in cases {
        match gearnoise::ros::parse_msg(&t, text) {
            Err(RosError::MsgParse {
                line: l, reason, ..
            }) => {
                assert_eq!(l, line, "{text}: {reason}");
                assert!(reason.contains(why), "{text}: `{reason}` lacks `{why}`");
            }
            other => panic!("{text}: {other:?}"),
        }
    }
    assert!(MsgSet::new().add("lowercase", "int32 a").is_err());
    let mut cyclic = MsgSet::new();
    cyclic.add("a/Loop", "Loop[] children").expect("parses");
    assert!(cyclic.dependencies("a/Loop").is_err());
    assert!(MsgSet::new().dependencies("a/Missing").is_err());
    assert!(
        MsgSet::from_ros2msg_schema("a/B", &format!("int32 x\n{SCHEMA_SEPARATOR}\nint32 y\n"))
            .is_err()
    );
    assert!(MsgSet::from_ros2msg_schema("a/B", &format!("int32 x\n{SCHEMA_SEPARATOR}\n")).is_err());
}

#[test]
fn decoder_handles_fixed_and_bounded_arrays_wstrings_nesting_and_empty_messages() {
    let set = fixture_set();
    let inner = Inner {
        w: "héllo ✓".encode_utf16().collect(),
        b: 0xAB,
    };
    let sample = Fixture {
        fixed: [-1, 2, -3],
        short_text: "8 bytes!".into(),
        bounded: vec![0.5, -0.25, 1e-3, 4.0],
        flag: true,
        label: "x".into(),
        inner: inner.clone(),
        inners: vec![
            inner.clone(),
            Inner {
                w: vec![0x41],
                b: 1,
            },
        ],
        small: -8,
        medium: 65_535,
        big: -1 << 40,
        letter: b'Q',
    };
    let payload = to_cdr_payload(&sample).expect("payload");
    let decoded = decode_payload(&set, "test_msgs/Fixture", &payload).expect("decode");
    let mut expected = to_value(&sample).expect("value");
    // The decoder reads the wstring as text; the serde mirror is UTF-16 units.
    let text = |s: &str| Value::String(s.into());
    if let Value::Struct(fields) = &mut expected {
        for (name, v) in fields.iter_mut() {
            match name.as_str() {
                "inner" => {
                    *v = Value::Struct(vec![
                        ("w".into(), text("héllo ✓")),
                        ("b".into(), Value::U8(0xAB)),
                    ])
                }
                "inners" => {
                    *v = Value::Array(vec![
                        Value::Struct(vec![
                            ("w".into(), text("héllo ✓")),
                            ("b".into(), Value::U8(0xAB)),
                        ]),
                        Value::Struct(vec![("w".into(), text("A")), ("b".into(), Value::U8(1))]),
                    ])
                }
                _ => {}
            }
        }
    }
    assert_eq!(decoded, expected);
    assert_eq!(
        decoded.path("inner.w").and_then(Value::as_str),
        Some("héllo ✓")
    );
    assert_eq!(
        decoded.get("big").and_then(Value::as_f64),
        Some(-((1u64 << 40) as f64))
    );
    assert_eq!(
        decoded.get("bounded").and_then(Value::to_f64_vec),
        Some(vec![0.5, -0.25, 1e-3_f32 as f64, 4.0])
    );
    assert_eq!(
        from_cdr_payload::<Fixture>(&payload).expect("typed"),
        sample
    );

    // Bounds are enforced.
    let over = Fixture {
        bounded: vec![0.0; 5],
        ..Fixture::default()
    };
    let p = to_cdr_payload(&over).expect("payload");
    assert!(decode_payload(&set, "test_msgs/Fixture", &p).is_err());
    let long = Fixture {
        short_text: "nine byte".into(),
        ..Fixture::default()
    };
    let p = to_cdr_payload(&long).expect("payload");
    assert!(decode_payload(&set, "test_msgs/Fixture", &p).is_err());

    // A message without fields is one placeholder byte.
    let (v, used) = decode_body(&set, "test_msgs/Empty", &[0], Endian::Little).expect("empty");
    assert_eq!((v, used), (Value::Struct(vec![]), 1));
}

#[test]
fn type_names_times_and_values() {
    assert_eq!(
        SHAFT_STATE.message_type_name().dds_msg_type(),
        "gearnoise_msgs::msg::dds_::ShaftState_"
    );
    assert_eq!(ShaftState::TYPE, SHAFT_STATE);
    assert_eq!(JOINT_STATE.ros2_name(), "sensor_msgs/msg/JointState");
    assert_eq!(JointState::TYPE.to_string(), "sensor_msgs/msg/JointState");
    assert_eq!(
        DiagnosticArray::TYPE.short_name(),
        "diagnostic_msgs/DiagnosticArray"
    );
    assert_eq!(Clock::TYPE.message_type_name().type_name(), "Clock");
    assert_eq!(
        TypeName::parse("std_msgs/msg/Header"),
        TypeName::parse("std_msgs/Header")
    );
    assert!(TypeName::parse("std_msgs/srv/Header").is_none());

    assert_eq!(
        Time::from_nanos(-1),
        Time {
            sec: -1,
            nanosec: 999_999_999
        }
    );
    assert_eq!(
        Time::from_nanos(1_500_000_000),
        Time {
            sec: 1,
            nanosec: 500_000_000
        }
    );
    assert_eq!(
        Time::from_secs_f64(-1.5),
        Time {
            sec: -2,
            nanosec: 500_000_000
        }
    );
    assert_eq!(
        Time {
            sec: -2,
            nanosec: 500_000_000
        }
        .as_secs_f64(),
        -1.5
    );
    assert_eq!(
        Time::from_nanos(i64::MAX),
        Time {
            sec: i32::MAX,
            nanosec: 999_999_999
        }
    );
    assert_eq!(
        Time::from_nanos(i64::MIN),
        Time {
            sec: i32::MIN,
            nanosec: 0
        }
    );
    let t = Time {
        sec: 1_700_000_000,
        nanosec: 42,
    };
    assert_eq!(Time::from_nanos(t.as_nanos()), t);
    let theirs: ros2_client::builtin_interfaces::Time = t.into();
    assert_eq!(theirs.to_nanos(), t.as_nanos());
    assert_eq!(Time::from(theirs), t);

    let v = to_value(&vibration_block()).expect("value");
    assert_eq!(v.path("header.stamp.sec"), Some(&Value::I32(1_700_000_002)));
    assert_eq!(
        v.path("header.frame_id").and_then(Value::as_str),
        Some("gearbox")
    );
    assert_eq!(
        v.get("dte_um").and_then(Value::to_f64_vec),
        Some(series(-9.0, 3))
    );
    assert!(v.path("header.nope").is_none());

    #[derive(serde::Serialize)]
    struct WithOption {
        x: Option<f64>,
    }
    assert!(matches!(
        to_value(&WithOption { x: None }),
        Err(RosError::Value(_))
    ));
}

/// `payload` padded as an XTypes 1.3 writer (Cyclone DDS) sends it: zeros up to the next
/// multiple of 4 bytes, their count in the low 2 bits of the options' second byte
/// (XTypes 1.3 §7.6.3.1.2).
fn xtypes_padded(payload: &[u8]) -> Vec<u8> {
    let mut p = payload.to_vec();
    let pad = (4 - p.len() % 4) % 4;
    p.extend(std::iter::repeat_n(0u8, pad));
    p[3] = pad as u8;
    p
}

#[test]
fn a_message_cut_short_and_zero_padded_is_rejected_by_its_padding_bits() {
    let state = ShaftState {
        header: Header::new(Time { sec: 5, nanosec: 6 }, "ab"),
        speed_rpm: 1.5,
        torque_nm: -2.0,
    };
    let good = to_cdr_payload(&state).expect("payload");
    assert_eq!(good.len() % 4, 0);
    let name = "gearnoise_msgs/ShaftState";
    for cut in 1..=3 {
        // The last `cut` bytes of torque_nm lost, the rest padded: without the padding
        // bits these bytes decode as a tiny torque (e.g. 3.3e-312 N·m).
        let bad = xtypes_padded(&good[..good.len() - cut]);
        assert_eq!(bad.len(), good.len(), "same length as the valid message");
        assert!(
            from_cdr_payload::<ShaftState>(&bad).is_err(),
            "cut by {cut} accepted as {:?}",
            from_cdr_payload::<ShaftState>(&bad)
        );
        assert!(decode_payload(set(), name, &bad).is_err(), "cut by {cut}");
    }
    // The valid message says 0 padding bytes: accepted, as before.
    assert_eq!(
        from_cdr_payload::<ShaftState>(&xtypes_padded(&good)).unwrap(),
        state
    );
}

#[test]
fn valid_padding_is_accepted_whether_announced_or_not() {
    // A Header with frame_id "ab" ends at body byte 15: one byte of padding.
    let header = Header::new(Time { sec: 5, nanosec: 6 }, "ab");
    let exact = to_cdr_payload(&header).expect("payload");
    assert_eq!(exact.len(), 4 + 15);
    let name = "std_msgs/Header";
    let padded = xtypes_padded(&exact);
    assert_eq!(padded[3], 1);
    assert_eq!(from_cdr_payload::<Header>(&padded).unwrap(), header);
    assert!(decode_payload(set(), name, &padded).is_ok());
    // Announced but not appended (the stored payload ends at the data).
    let mut announced = exact.clone();
    announced[3] = 1;
    assert_eq!(from_cdr_payload::<Header>(&announced).unwrap(), header);
    // Not announced (options 0, as RTPS 2.3 writers and RustDDS send): up to 3 bytes.
    let mut legacy = exact.clone();
    legacy.push(0);
    assert_eq!(from_cdr_payload::<Header>(&legacy).unwrap(), header);
    // The NUL of "ab" cut and padded: the string no longer fits.
    let cut = xtypes_padded(&exact[..exact.len() - 1]);
    assert!(from_cdr_payload::<Header>(&cut).is_err());
    assert!(decode_payload(set(), name, &cut).is_err());
    // Padding bits that contradict the length (2 + 15 is not a multiple of 4), or
    // announce more padding than there is body.
    let mut wrong = exact.clone();
    wrong[3] = 2;
    assert!(matches!(
        from_cdr_payload::<Header>(&wrong),
        Err(RosError::Payload(_))
    ));
    assert!(matches!(
        decode_payload(set(), name, &wrong),
        Err(RosError::Payload(_))
    ));
    assert!(matches!(
        from_cdr_payload::<Header>(&[0, 1, 0, 3]),
        Err(RosError::Payload(_))
    ));
    // Announced padding followed by more bytes than announced: not the declared size.
    let mut extra = padded.clone();
    extra.extend([0; 4]);
    extra[3] = 1;
    assert!(from_cdr_payload::<Header>(&extra).is_err());
}

//! The `gearnoise_msgs` interface package (`msgs/`) against its Rust mirror
//! (`gearnoise::ros`): every `.msg` parses; every serde type has the fields,
//! order and primitive widths of its `.msg` (checked on the serde value tree
//! and by decoding its CDR payload with the schema-driven decoder); payloads
//! round-trip; schema texts carry their dependencies; package.xml and
//! CMakeLists.txt list every message. No DDS is opened.

use std::fmt::Debug;
use std::path::{Path, PathBuf};

use gearnoise::ros::messages::{
    CLOCK, GEARNOISE_MSGS, GEARNOISE_TYPES, HARMONIC_SPL, STANDARD_TYPES, VIBRATION_BLOCK,
};
use gearnoise::ros::msg_schema::{BaseType, TypeName, EMBEDDED, SCHEMA_SEPARATOR};
use gearnoise::ros::{
    decode_payload, from_cdr_payload, ros2msg_schema, to_cdr_payload, to_value, Clock,
    DiagnosticStatus, KeyValue, MsgSet, RosError, RosMessage, SurfaceProfile, Time, CDR_LE_HEADER,
};

#[path = "messages/cdr_and_parser.rs"]
mod cdr_and_parser;
#[path = "messages/samples.rs"]
mod samples;

use samples::*;

fn msgs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("msgs")
}

/// The Rust type `T` mirrors its `.msg`: shape, CDR layout (decoded by the
/// schema-driven decoder, from the embedded set and from the schema text),
/// and a typed round trip. Returns the type checked.
fn check_mirror<T: RosMessage + PartialEq + Debug + Default>(sample: &T) -> String {
    let name = T::TYPE.short_name();
    let spec = set()
        .get(&name)
        .unwrap_or_else(|| panic!("{name} is embedded"));
    let value = to_value(sample).expect("serde value");
    check_shape(set(), spec, &value, &name);

    let payload = to_cdr_payload(sample).expect("CDR payload");
    assert_eq!(payload[..4], CDR_LE_HEADER, "{name}: encapsulation header");
    let decoded = decode_payload(set(), &name, &payload).expect("schema-driven decoding");
    assert_eq!(decoded, value, "{name}: decoded payload vs the serde value");

    let schema = ros2msg_schema(&T::TYPE.ros2_name()).expect("schema text");
    let from_schema =
        MsgSet::from_ros2msg_schema(&T::TYPE.ros2_name(), &schema).expect("parse schema");
    assert_eq!(
        decode_payload(&from_schema, &name, &payload).expect("decode"),
        value
    );

    let back: T = from_cdr_payload(&payload).expect("typed decoding");
    assert_eq!(&back, sample, "{name}: round trip");
    let empty = T::default();
    let back: T = from_cdr_payload(&to_cdr_payload(&empty).expect("payload")).expect("decoding");
    assert_eq!(back, empty, "{name}: round trip of the default");
    name
}

#[test]
fn every_rust_type_mirrors_its_msg_file() {
    let mut checked = vec![
        check_mirror(&Time {
            sec: -3,
            nanosec: 7,
        }),
        check_mirror(&header(9)),
        check_mirror(&shaft_state()),
        check_mirror(&surface_profile()),
        check_mirror(&vibration_block()),
        check_mirror(&harmonic_level(4)),
        check_mirror(&harmonic_spl()),
        check_mirror(&harmonic_comparison()),
        check_mirror(&joint_state()),
        check_mirror(&Clock {
            clock: Time {
                sec: 12,
                nanosec: 500,
            },
        }),
        check_mirror(&diagnostic_array()),
        check_mirror(&diagnostic_status(DiagnosticStatus::STALE)),
        check_mirror(&KeyValue::new("k", "v")),
        check_mirror(&imu()),
        check_mirror(&vector3(2.0)),
        check_mirror(&quaternion()),
        check_mirror(&accel()),
        check_mirror(&accel_stamped()),
        check_mirror(&float64_multi_array()),
        check_mirror(&multi_array_layout()),
        check_mirror(&multi_array_dimension()),
        check_mirror(&gearnoise::ros::StringMsg {
            data: "format_version: '1'".into(),
        }),
        check_mirror(&parameter_event()),
        check_mirror(&parameter("node.max_speed_rpm", 2500.0)),
        check_mirror(&parameter_value(0.25)),
    ];
    checked.sort();
    let mut all: Vec<String> = GEARNOISE_TYPES
        .iter()
        .chain(&STANDARD_TYPES)
        .map(|t| t.short_name())
        .collect();
    all.sort();
    assert_eq!(checked, all, "every mirrored type is checked");
    let mut embedded: Vec<String> = set().types().map(ToString::to_string).collect();
    embedded.sort();
    assert_eq!(embedded, all, "every embedded definition has a Rust mirror");
}

/// `dir/*.msg` as (file stem, text), sorted.
fn msg_files(dir: &Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "msg"))
        .map(|p| {
            let stem = p.file_stem().expect("stem").to_string_lossy().into_owned();
            (stem, std::fs::read_to_string(&p).expect("read .msg"))
        })
        .collect();
    out.sort();
    out
}

/// Every `.msg` file on disk, as (`pkg/Type`, text), sorted.
fn all_msg_files() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = msg_files(&msgs_dir().join("msg"))
        .into_iter()
        .map(|(n, t)| (format!("{GEARNOISE_MSGS}/{n}"), t))
        .collect();
    for pkg in std::fs::read_dir(msgs_dir().join("standard")).expect("msgs/standard") {
        let pkg = pkg.expect("entry").path();
        if pkg.is_dir() {
            let p = pkg
                .file_name()
                .expect("name")
                .to_string_lossy()
                .into_owned();
            out.extend(
                msg_files(&pkg)
                    .into_iter()
                    .map(|(n, t)| (format!("{p}/{n}"), t)),
            );
        }
    }
    out.sort();
    out
}

#[test]
fn every_msg_file_parses_and_is_embedded() {
    let files = all_msg_files();
    let mut embedded: Vec<(String, String)> = EMBEDDED
        .iter()
        .map(|(p, n, t)| (format!("{p}/{n}"), t.to_string()))
        .collect();
    embedded.sort();
    assert_eq!(
        files, embedded,
        "msgs/msg and msgs/standard vs the embedded definitions"
    );
    for (name, text) in &files {
        let t = TypeName::parse(name).expect("type name");
        let spec = gearnoise::ros::parse_msg(&t, text).unwrap_or_else(|e| panic!("{e}"));
        assert!(!spec.fields.is_empty(), "{name} has fields");
        for dep in spec.direct_dependencies() {
            assert!(
                set().get_name(dep).is_some(),
                "{name}: dependency {dep} is embedded"
            );
        }
    }
}

#[test]
fn every_gearnoise_field_is_commented_with_its_unit() {
    const UNITS: [&str; 12] = [
        ", s",
        "rpm",
        "N·m",
        "µm",
        "1/m",
        "rad",
        "Hz",
        "m/s²",
        ", N",
        "mm",
        "dB",
        "dimensionless",
    ];
    for t in GEARNOISE_TYPES {
        let spec = set().get(&t.short_name()).expect("embedded");
        for f in &spec.fields {
            let c = &f.comment;
            assert!(!c.is_empty(), "{t}.{}: no comment", f.name);
            let ok = match &f.ty.base {
                BaseType::Primitive(_) => {
                    UNITS.iter().any(|u| c.contains(u))
                        || !spec.constants.is_empty()
                            && spec.constants.iter().all(|k| c.contains(&k.name))
                }
                BaseType::String(_) => c.contains("one of"),
                BaseType::WString(_) => false,
                BaseType::Msg(_) => true,
            };
            assert!(
                ok,
                "{t}.{}: comment `{c}` names no unit (or accepted values)",
                f.name
            );
        }
    }
}

#[test]
fn constants_of_the_msg_files_match_the_rust_constants() {
    let value = |ty: &str, name: &str| -> u8 {
        let c = set()
            .get(ty)
            .and_then(|s| s.constant(name))
            .unwrap_or_else(|| panic!("{ty}.{name}"));
        c.value.parse().expect("u8 literal")
    };
    assert_eq!(
        value("gearnoise_msgs/SurfaceProfile", "PINION"),
        SurfaceProfile::PINION
    );
    assert_eq!(
        value("gearnoise_msgs/SurfaceProfile", "GEAR"),
        SurfaceProfile::GEAR
    );
    let d = "diagnostic_msgs/DiagnosticStatus";
    assert_eq!(value(d, "OK"), DiagnosticStatus::OK);
    assert_eq!(value(d, "WARN"), DiagnosticStatus::WARN);
    assert_eq!(value(d, "ERROR"), DiagnosticStatus::ERROR);
    assert_eq!(value(d, "STALE"), DiagnosticStatus::STALE);
    assert_eq!(set().get(d).expect("status").constants.len(), 4);
    assert_eq!(
        set()
            .get("gearnoise_msgs/SurfaceProfile")
            .expect("profile")
            .constants
            .len(),
        2
    );
}

fn schema_deps(type_name: &str) -> Vec<String> {
    let schema = ros2msg_schema(type_name).expect("schema text");
    let lines: Vec<&str> = schema.lines().collect();
    let mut deps = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if line.starts_with('=') {
            assert_eq!(*line, "=".repeat(80), "{type_name}: separator line");
            let msg = lines.get(i + 1).and_then(|l| l.strip_prefix("MSG: "));
            deps.push(msg.expect("`MSG: pkg/Type` after the separator").to_owned());
        }
    }
    deps
}

#[test]
fn schema_texts_carry_every_dependency_once() {
    let sep = format!("{}\nMSG: ", "=".repeat(80));
    assert_eq!(SCHEMA_SEPARATOR, "=".repeat(80));
    let section = |dep: &str| {
        format!(
            "{sep}{dep}\n{}\n",
            set().text(dep).expect("text").trim_end()
        )
    };
    for t in [VIBRATION_BLOCK, HARMONIC_SPL] {
        let schema = ros2msg_schema(&t.ros2_name()).expect("schema");
        let own = set().text(&t.short_name()).expect("text");
        assert!(
            schema.starts_with(own.trim_end()),
            "{t}: starts with its own definition"
        );
        for dep in ["std_msgs/Header", "builtin_interfaces/Time"] {
            assert!(schema.contains(&section(dep)), "{t}: {dep} in\n{schema}");
        }
    }
    let spl = ros2msg_schema("gearnoise_msgs/HarmonicSpl").expect("schema");
    assert!(
        spl.contains(&section("gearnoise_msgs/HarmonicLevel")),
        "{spl}"
    );
    assert!(!ros2msg_schema("gearnoise_msgs/VibrationBlock")
        .expect("schema")
        .contains("HarmonicLevel"));
    let header_time = ["std_msgs/Header", "builtin_interfaces/Time"];
    assert_eq!(schema_deps("gearnoise_msgs/VibrationBlock"), header_time);
    assert_eq!(schema_deps("gearnoise_msgs/msg/ShaftState"), header_time);
    assert_eq!(
        schema_deps("gearnoise_msgs/HarmonicSpl"),
        [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "gearnoise_msgs/HarmonicLevel"
        ]
    );
    assert_eq!(
        schema_deps("diagnostic_msgs/DiagnosticArray"),
        [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "diagnostic_msgs/DiagnosticStatus",
            "diagnostic_msgs/KeyValue"
        ]
    );
    assert!(schema_deps("gearnoise_msgs/HarmonicLevel").is_empty());
    assert_eq!(schema_deps(&CLOCK.ros2_name()), ["builtin_interfaces/Time"]);
    assert!(matches!(
        ros2msg_schema("gearnoise_msgs/Nope"),
        Err(RosError::UnknownType(_))
    ));
    assert!(matches!(
        ros2msg_schema("not a type"),
        Err(RosError::UnknownType(_))
    ));
}

#[test]
fn package_xml_and_cmakelists_declare_the_interface_package() {
    let xml = std::fs::read_to_string(msgs_dir().join("package.xml")).expect("package.xml");
    let doc = roxmltree::Document::parse(&xml).expect("well-formed package.xml");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "package");
    assert_eq!(root.attribute("format"), Some("3"));
    let texts = |tag: &str| -> Vec<String> {
        root.children()
            .filter(|n| n.tag_name().name() == tag)
            .filter_map(|n| n.text().map(str::trim).map(str::to_owned))
            .collect()
    };
    assert_eq!(texts("name"), [GEARNOISE_MSGS]);
    assert_eq!(
        texts("buildtool_depend"),
        ["ament_cmake", "rosidl_default_generators"]
    );
    assert_eq!(texts("depend"), ["std_msgs", "builtin_interfaces"]);
    assert_eq!(texts("exec_depend"), ["rosidl_default_runtime"]);
    assert_eq!(texts("member_of_group"), ["rosidl_interface_packages"]);

    let cmake = std::fs::read_to_string(msgs_dir().join("CMakeLists.txt")).expect("CMakeLists.txt");
    assert!(cmake.contains("project(gearnoise_msgs)"));
    assert!(cmake.contains("find_package(rosidl_default_generators REQUIRED)"));
    let block = cmake
        .split("rosidl_generate_interfaces(${PROJECT_NAME}")
        .nth(1)
        .and_then(|rest| rest.split(')').next())
        .expect("rosidl_generate_interfaces(${PROJECT_NAME} ...)");
    let listed: Vec<&str> = block.split('"').skip(1).step_by(2).collect();
    let expected: Vec<String> = GEARNOISE_TYPES
        .iter()
        .map(|t| format!("msg/{}.msg", t.name))
        .collect();
    assert_eq!(
        listed, expected,
        "CMakeLists lists the messages in GEARNOISE_TYPES order"
    );
    let on_disk: Vec<String> = msg_files(&msgs_dir().join("msg"))
        .into_iter()
        .map(|(n, _)| format!("msg/{n}.msg"))
        .collect();
    let mut sorted = expected.clone();
    sorted.sort();
    assert_eq!(on_disk, sorted, "every file of msgs/msg is listed");
    let deps: Vec<&str> = block
        .split("DEPENDENCIES")
        .nth(1)
        .expect("DEPENDENCIES")
        .split_whitespace()
        .collect();
    assert_eq!(deps, ["std_msgs", "builtin_interfaces"]);
    // Every package the messages use is a dependency of both files.
    for t in GEARNOISE_TYPES {
        for dep in set().dependencies(&t.short_name()).expect("deps") {
            if dep.package != GEARNOISE_MSGS {
                assert!(
                    deps.contains(&dep.package.as_str()),
                    "{t}: {dep} in DEPENDENCIES"
                );
                assert!(
                    texts("depend").contains(&dep.package),
                    "{t}: {dep} in package.xml"
                );
            }
        }
    }
}

#[test]
fn parameter_values_carry_every_kind_of_gearnoise_value_in_set_syntax() {
    use gearnoise::config::Value as P;
    for v in [
        P::Bool(true),
        P::Int(-31),
        P::Float(30.000000000000004),
        P::Word("shaft: 1 #a".into()),
        P::FloatList(vec![0.1, 1e-7]),
        P::WordList(vec!["stiffness".into(), "friction".into()]),
    ] {
        let flow = gearnoise::ros::ParameterValue::of(&v).to_flow().unwrap();
        assert_eq!(flow, v.to_yaml_flow(), "{v:?}");
    }
    let unset = gearnoise::ros::ParameterValue::default();
    let err = unset.to_flow().unwrap_err();
    assert!(err.contains("parameter type 0"), "{err}");
}

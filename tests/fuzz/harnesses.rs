//! One harness per decoder or parser that takes outside bytes, each with a corpus of valid
//! inputs of its format (the repository's bags, configs and tables, and messages encoded
//! here). A harness may return any error; it must not panic.
//!
//! Shared by the seeded smoke run (`tests/fuzz`) and the coverage-guided libFuzzer targets
//! (`fuzz/fuzz_targets`, one per harness): the includer defines `REPO_ROOT`, the
//! repository's root folder. They use the layer crates they test (crates/*), not the
//! application, so the instrumented build of `fuzz/` compiles no DDS, Arrow or Parquet.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use gearnoise_core::config::ParamSet;
use gearnoise_messages::cdr_extract::Extractor;
use gearnoise_messages::types::{GEARNOISE_TYPES, STANDARD_TYPES};
use gearnoise_messages::{
    decode_payload, from_cdr_payload, to_cdr_payload, AccelStamped, DiagnosticArray,
    DiagnosticStatus, Float64MultiArray, HarmonicSpl, Header, Imu, JointState, KeyValue, MsgSet,
    ShaftState, SurfaceProfile, Time, VibrationBlock,
};
use gearnoise_model::acoustics::{Axis, TransferFunction};
use gearnoise_model::excitation::stiffness::StiffnessTable;
use gearnoise_model::excitation::undulation::ToothTraces;
use gearnoise_model::excitation::MeshModel;
use gearnoise_recording::{recover_with, BagMetadata, BagReader, ReadOptions, WriterOptions};
use gearnoise_session::session::InputKind;

/// A harness: what it parses, where its seeds come from, and the function that takes the
/// bytes (any result is fine; a panic is a crash).
pub struct Harness {
    pub name: &'static str,
    pub corpus: Vec<Vec<u8>>,
    /// Mutants are cut to this many bytes.
    pub max_len: usize,
    pub run: fn(&[u8]),
}

fn repo(path: &str) -> PathBuf {
    Path::new(super::REPO_ROOT).join(path)
}

fn read(path: &str) -> Vec<u8> {
    std::fs::read(repo(path)).unwrap_or_else(|e| panic!("corpus file {path}: {e}"))
}

fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

/// Where the scratch files go: `/dev/shm` (a tmpfs) when it takes a file, else the temp
/// directory. The MCAP harnesses write, read and delete a file (and `mcap_recover` a bag
/// directory) per case; on a disk file system that metadata work, not the parsing, was most
/// of a case (`mcap_recover`: ~10 ms a case in /tmp on ext4, ~2 ms in /dev/shm).
fn scratch_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let shm = Path::new("/dev/shm");
        let probe = shm.join(format!("gearnoise-fuzz-{}.probe", std::process::id()));
        if std::fs::write(&probe, b"").is_ok() {
            let _ = std::fs::remove_file(&probe);
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        }
    })
}

/// A scratch path of this process and thread (each test thread fuzzes its own harness).
fn scratch(ext: &str) -> PathBuf {
    let thread = format!("{:?}", std::thread::current().id());
    let tag: String = thread.chars().filter(|c| c.is_ascii_digit()).collect();
    scratch_dir().join(format!("gearnoise-fuzz-{}-{tag}.{ext}", std::process::id()))
}

fn types() -> Vec<String> {
    GEARNOISE_TYPES
        .iter()
        .chain(STANDARD_TYPES.iter())
        .map(|t| t.short_name())
        .collect()
}

fn set() -> &'static MsgSet {
    MsgSet::embedded().expect("embedded definitions")
}

fn mcap_corpus() -> Vec<Vec<u8>> {
    [
        "bags/broken/bad_crc.mcap",
        "bags/broken/truncated_mid_chunk.mcap",
        "bags/broken/unknown_schema_encoding.mcap",
        "bags/broken/not_mcap.mcap",
        "bags/runup/runup_0.mcap",
    ]
    .iter()
    .map(|p| read(p))
    .collect()
}

/// MCAP reading, strict and tolerant: open, topics, metadata records, every message.
pub fn mcap_read(data: &[u8]) {
    let path = scratch("mcap");
    std::fs::write(&path, data).expect("scratch file");
    for tolerant in [false, true] {
        if let Ok(r) = BagReader::open_with(&path, ReadOptions { tolerant }) {
            let _ = r.topics().len() + r.metadata_records().len();
            for m in r.messages() {
                if m.is_err() {
                    break;
                }
            }
        }
    }
    let _ = std::fs::remove_file(&path);
}

/// `recover` of a damaged file into a new bag.
pub fn mcap_recover(data: &[u8]) {
    let input = scratch("mcap");
    let output = scratch("out");
    std::fs::write(&input, data).expect("scratch file");
    let _ = std::fs::remove_dir_all(&output);
    let _ = recover_with(&input, &output, WriterOptions::default());
    let _ = std::fs::remove_dir_all(&output);
    let _ = std::fs::remove_file(&input);
}

/// Payload seeds: `selector byte, payload` of messages with content.
fn cdr_corpus() -> Vec<Vec<u8>> {
    let header = Header::new(Time::from_nanos(1_700_000_000_123_456_789), "pinion_shaft");
    let with = |selector: usize, payload: Vec<u8>| {
        let mut v = vec![selector as u8];
        v.extend(payload);
        v
    };
    let names = types();
    let at = |short: &str| names.iter().position(|n| n == short).expect("known type");
    let p = |r: gearnoise_messages::RosResult<Vec<u8>>| r.expect("payload");
    vec![
        with(
            at("gearnoise_msgs/ShaftState"),
            p(to_cdr_payload(&ShaftState {
                header: header.clone(),
                speed_rpm: 3000.0,
                torque_nm: 45.2,
            })),
        ),
        with(
            at("sensor_msgs/JointState"),
            p(to_cdr_payload(&JointState {
                header: header.clone(),
                name: vec!["pinion_shaft".into()],
                position: vec![0.5],
                velocity: vec![314.0],
                effort: vec![45.2],
            })),
        ),
        with(
            at("gearnoise_msgs/SurfaceProfile"),
            p(to_cdr_payload(&SurfaceProfile {
                header: header.clone(),
                kind: "random_phase".into(),
                coordinate: "roll".into(),
                phase_distribution: "uniform".into(),
                phases_rad: vec![0.1; 28],
                heights_um: vec![1.0, 2.0],
                ..SurfaceProfile::default()
            })),
        ),
        with(
            at("gearnoise_msgs/VibrationBlock"),
            p(to_cdr_payload(&VibrationBlock {
                header: header.clone(),
                sample_rate_hz: 51200.0,
                accel_px: vec![1.0, -2.0, 3.0],
                dte_um: vec![0.5],
                ..VibrationBlock::default()
            })),
        ),
        with(
            at("diagnostic_msgs/DiagnosticArray"),
            p(to_cdr_payload(&DiagnosticArray {
                header: header.clone(),
                status: vec![DiagnosticStatus {
                    level: 1,
                    name: "n".into(),
                    message: "m".into(),
                    hardware_id: "h".into(),
                    values: vec![KeyValue::new("k", "v")],
                }],
            })),
        ),
        with(at("sensor_msgs/Imu"), p(to_cdr_payload(&Imu::default()))),
        with(
            at("std_msgs/Float64MultiArray"),
            p(to_cdr_payload(&Float64MultiArray {
                data: vec![1.0, 2.0],
                ..Float64MultiArray::default()
            })),
        ),
        with(
            at("gearnoise_msgs/HarmonicSpl"),
            p(to_cdr_payload(&HarmonicSpl::default())),
        ),
    ]
}

/// Typed decoding (serde, as the node and replay decode inputs) of the selected type.
pub fn cdr_typed(data: &[u8]) {
    let Some((&selector, payload)) = data.split_first() else {
        return;
    };
    let name = &types()[selector as usize % types().len()];
    if let Some(kind) = InputKind::of_type(name) {
        let _ = kind.decode(payload);
    }
    match name.as_str() {
        "gearnoise_msgs/VibrationBlock" => drop(from_cdr_payload::<VibrationBlock>(payload)),
        "gearnoise_msgs/HarmonicSpl" => drop(from_cdr_payload::<HarmonicSpl>(payload)),
        "diagnostic_msgs/DiagnosticArray" => drop(from_cdr_payload::<DiagnosticArray>(payload)),
        "sensor_msgs/Imu" => drop(from_cdr_payload::<Imu>(payload)),
        "geometry_msgs/AccelStamped" => drop(from_cdr_payload::<AccelStamped>(payload)),
        "std_msgs/Float64MultiArray" => drop(from_cdr_payload::<Float64MultiArray>(payload)),
        _ => {}
    }
}

/// Schema-driven decoding (as `compare` and the bag tools read any stream).
pub fn cdr_dynamic(data: &[u8]) {
    let Some((&selector, payload)) = data.split_first() else {
        return;
    };
    let names = types();
    let _ = decode_payload(set(), &names[selector as usize % names.len()], payload);
}

fn schema_corpus() -> Vec<Vec<u8>> {
    types()
        .iter()
        .map(|t| {
            let mut v = format!("{t}\n").into_bytes();
            v.extend(
                gearnoise_messages::ros2msg_schema(t)
                    .expect("schema")
                    .into_bytes(),
            );
            v
        })
        .collect()
}

/// `ros2msg` schema text (an MCAP channel's schema): first line the type, then the text;
/// a parsed set then decodes the sample payload of a VibrationBlock with it.
pub fn msg_schema(data: &[u8]) {
    let t = text(data);
    let (main, schema) = t.split_once('\n').unwrap_or((&t, ""));
    if let Ok(set) = MsgSet::from_ros2msg_schema(main.trim(), schema) {
        let _ = set.ros2msg_schema(main.trim());
        static PAYLOAD: OnceLock<Vec<u8>> = OnceLock::new();
        let payload = PAYLOAD.get_or_init(|| cdr_corpus()[3][1..].to_vec());
        let _ = decode_payload(&set, main.trim(), payload);
    }
}

pub fn metadata_yaml(data: &[u8]) {
    let _ = BagMetadata::from_yaml(&text(data), Path::new("metadata.yaml"));
}

pub fn param_yaml(data: &[u8]) {
    let mut p = ParamSet::nasa_glenn();
    let _ = p.apply_yaml_text(&text(data), "fuzz.yaml", None);
}

/// `--set name=value` lines, applied in turn.
pub fn param_set(data: &[u8]) {
    let mut p = ParamSet::nasa_glenn();
    for line in text(data).lines() {
        let _ = p.apply_set(line);
    }
}

fn pair() -> &'static gearnoise_model::gear::GearPair {
    static PAIR: OnceLock<gearnoise_model::gear::GearPair> = OnceLock::new();
    PAIR.get_or_init(|| {
        MeshModel::from_params(&ParamSet::nasa_glenn().typed())
            .expect("reference model")
            .pair
    })
}

pub fn csv_stiffness(data: &[u8]) {
    let _ = StiffnessTable::from_csv_text(&text(data), pair(), "fuzz.csv");
}

pub fn csv_traces(data: &[u8]) {
    let _ = ToothTraces::from_csv_text(&text(data), 28, "undulation.pinion.trace_file", "f.csv");
}

pub fn csv_transfer(data: &[u8]) {
    if let Ok(tf) = TransferFunction::from_csv_text(&text(data), "fuzz.csv") {
        for f in [0.0, 1.0, 4550.0, 1e9, f64::NAN] {
            let _ = tf.gamma(Axis::X, f);
            let _ = tf.gamma(Axis::Y, f);
        }
    }
}

/// `compare` field paths: first line the type, then one path per line, compiled and
/// applied to the sample payload of that type when there is one.
pub fn field_path(data: &[u8]) {
    let t = text(data);
    let mut lines = t.lines();
    let type_name = lines.next().unwrap_or("").trim().to_string();
    let paths: Vec<&str> = lines.take(16).collect();
    if let Ok(x) = Extractor::new(set(), &type_name, &paths) {
        let mut out = vec![Vec::new(); paths.len()];
        for seed in cdr_corpus() {
            let _ = x.extract(&seed[1..], &mut out);
        }
    }
}

fn lines(items: &[&str]) -> Vec<Vec<u8>> {
    items.iter().map(|s| s.as_bytes().to_vec()).collect()
}

/// Every harness with its corpus.
pub fn all() -> Vec<Harness> {
    let stiffness: String = std::iter::once("roll_position,stiffness_n_per_m,torque_nm\n".into())
        .chain((0..40).map(|i| format!("{},{},45.2\n", i as f64 * 0.04, 3.0e8 + 1e7 * i as f64)))
        .collect();
    let traces: String = std::iter::once("tooth,coordinate_mm,deviation_um\n".to_string())
        .chain((0..28).flat_map(|t| (0..4).map(move |k| format!("{t},{},{}\n", k, 0.1 * k as f64))))
        .collect();
    vec![
        Harness {
            name: "mcap_read",
            corpus: mcap_corpus(),
            max_len: 1 << 16,
            run: mcap_read,
        },
        Harness {
            name: "mcap_recover",
            corpus: mcap_corpus(),
            max_len: 1 << 16,
            run: mcap_recover,
        },
        Harness {
            name: "cdr_typed",
            corpus: cdr_corpus(),
            max_len: 4096,
            run: cdr_typed,
        },
        Harness {
            name: "cdr_dynamic",
            corpus: cdr_corpus(),
            max_len: 4096,
            run: cdr_dynamic,
        },
        Harness {
            name: "msg_schema",
            corpus: schema_corpus(),
            max_len: 8192,
            run: msg_schema,
        },
        Harness {
            name: "metadata_yaml",
            corpus: vec![
                read("bags/runup/metadata.yaml"),
                read("bags/compare_demo/metadata.yaml"),
            ],
            max_len: 16384,
            run: metadata_yaml,
        },
        Harness {
            name: "param_yaml",
            corpus: vec![
                read("launch-configs/nasa_glenn.yaml"),
                read("launch-configs/nasa_rig_transfer.yaml"),
                read("bags/runup.yaml"),
            ],
            max_len: 16384,
            run: param_yaml,
        },
        Harness {
            name: "param_set",
            corpus: lines(&[
                "operating.speed_rpm=3000\noperating.torque_nm=45.2",
                "undulation.pinion.kind=random_phase\nundulation.pinion.phases_rad=[0.1, 0.2]",
                "mesh.stiffness.model=analytical\nanalysis.harmonics=5",
                "gear.pinion.teeth=28\nfriction.model=xu_ehl\nnode.max_speed_rpm=1e4",
            ]),
            max_len: 4096,
            run: param_set,
        },
        Harness {
            name: "csv_stiffness",
            corpus: vec![stiffness.into_bytes()],
            max_len: 8192,
            run: csv_stiffness,
        },
        Harness {
            name: "csv_traces",
            corpus: vec![traces.into_bytes()],
            max_len: 8192,
            run: csv_traces,
        },
        Harness {
            name: "csv_transfer",
            corpus: vec![
                read("launch-configs/nasa_rig_transfer.csv"),
                b"frequency_hz,magnitude_db,phase_x_deg,phase_y_deg\n100,80,-30,180\n200,80,-90,0\n"
                    .to_vec(),
                b"frequency_hz,magnitude_pa_per_g\n100,1\n200,2\n".to_vec(),
            ],
            max_len: 8192,
            run: csv_transfer,
        },
        Harness {
            name: "field_path",
            corpus: lines(&[
                "gearnoise_msgs/VibrationBlock\naccel_px\nheader.stamp\nspeed_rpm",
                "sensor_msgs/msg/Imu\nlinear_acceleration.x\nangular_velocity.z",
                "std_msgs/Float64MultiArray\ndata\nlayout.dim[0].size",
                "gearnoise_msgs/HarmonicSpl\nharmonics[2].spl_px_db\nharmonics.frequency_hz",
            ]),
            max_len: 1024,
            run: field_path,
        },
    ]
}

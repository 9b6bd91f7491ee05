//! `gearnoise._gearnoise`: the extension module under the `gearnoise` Python
//! package (`python/gearnoise/`). Every function is a thin call of
//! gearnoise-commands, the code behind the CLI's `analyze`, `sweep`,
//! `compare` and `replay`, with the GIL released while it computes. Tables
//! come back as Arrow IPC stream bytes (exact buffers) that the Python side
//! opens with `pyarrow.ipc.open_stream`; errors raise `GearnoiseError` with
//! the CLI's one-line message; parameter warnings are returned for the Python
//! side to issue as `warnings.warn`.
#![forbid(unsafe_code)]

use std::path::PathBuf;

use gearnoise_commands::analyze::{self, parse_method, Reference};
use gearnoise_commands::compare::{self as comparison, Settings};
use gearnoise_commands::{replay, sweep, RecordedSources, Sources};
use gearnoise_session::error::{Result, SessionError};
use gearnoise_tables::{ipc_stream, Provenance, RecordBatch};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

create_exception!(
    _gearnoise,
    GearnoiseError,
    PyValueError,
    "Bad input or a failed run: the message is the CLI's one line (`gearnoise: error: ...`)."
);

/// Payload and the parameter warnings collected on the way.
type Warned<T> = (T, Vec<String>);

fn to_py(e: impl Into<SessionError>) -> PyErr {
    GearnoiseError::new_err(e.into().to_string())
}

fn sources(preset: String, config: Vec<PathBuf>, set: Vec<String>) -> Sources {
    Sources {
        preset,
        config,
        set,
    }
}

/// Runs `f` without the GIL, collecting warnings.
fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&mut Vec<String>) -> Result<T> + Send,
) -> PyResult<Warned<T>> {
    py.detach(|| {
        let mut warnings = Vec::new();
        f(&mut warnings).map(|v| (v, warnings))
    })
    .map_err(to_py)
}

fn bytes<'py>(py: Python<'py>, batch: &RecordBatch) -> PyResult<Bound<'py, PyBytes>> {
    let data = py.detach(|| ipc_stream(batch)).map_err(to_py)?;
    Ok(PyBytes::new(py, &data))
}

/// `analyze --json` of the parameters: (JSON text, warnings).
#[pyfunction]
#[pyo3(signature = (preset, config, set, method, relative_to=None))]
fn analyze_json(
    py: Python<'_>,
    preset: String,
    config: Vec<PathBuf>,
    set: Vec<String>,
    method: String,
    relative_to: Option<String>,
) -> PyResult<Warned<String>> {
    detached(py, move |w| {
        let params = sources(preset, config, set).load(w)?;
        let method = parse_method(&method)?;
        let reference = relative_to.as_deref().map(Reference::parse).transpose()?;
        let analysis = analyze::run(&params, method, reference)?;
        Ok(analysis.to_json().to_string())
    })
}

/// `analyze --parquet` table of the parameters: (IPC bytes, warnings).
#[pyfunction]
fn analyze_table<'py>(
    py: Python<'py>,
    preset: String,
    config: Vec<PathBuf>,
    set: Vec<String>,
    method: String,
) -> PyResult<Warned<Bound<'py, PyBytes>>> {
    let (batch, w) = detached(py, move |w| {
        let params = sources(preset, config, set).load(w)?;
        let analysis = analyze::run(&params, parse_method(&method)?, None)?;
        Ok(gearnoise_tables::analysis_table(
            &analysis.report,
            &params,
            &Provenance::of_command("analyze"),
        )?)
    })?;
    Ok((bytes(py, &batch)?, w))
}

/// `sweep --parquet` table: (IPC bytes, sweep --json text, warnings).
#[pyfunction]
#[pyo3(signature = (over, preset, config, set, method, jobs=None))]
#[allow(clippy::type_complexity)]
fn sweep_table<'py>(
    py: Python<'py>,
    over: Vec<String>,
    preset: String,
    config: Vec<PathBuf>,
    set: Vec<String>,
    method: String,
    jobs: Option<usize>,
) -> PyResult<(Bound<'py, PyBytes>, String, Vec<String>)> {
    let ((batch, json), w) = detached(py, move |w| {
        let base = sources(preset, config, set).load(w)?;
        let grid = sweep::grid(&over)?;
        let method = parse_method(&method)?;
        let swept = sweep::run(&base, grid, method, sweep::jobs(jobs)?, |_| {});
        if let Some(e) = swept.all_failed() {
            return Err(e.into());
        }
        let provenance = Provenance::of_command("sweep");
        let batch = gearnoise_tables::sweep_table(&base, &swept.grid, &swept.points, &provenance)?;
        let json = gearnoise_model::analysis::sweep_json(&swept.grid, &swept.points);
        Ok((batch, json.to_string()))
    })?;
    Ok((bytes(py, &batch)?, json, w))
}

/// The parameter sources of a command on a bag, as the Python side passes
/// them: (preset, config files, `--set` assignments, no_recorded_parameters,
/// allow_recorded_files).
type SourcesArg = (String, Vec<PathBuf>, Vec<String>, bool, bool);

fn recorded((preset, config, set, no_recorded, allow_files): SourcesArg) -> RecordedSources {
    RecordedSources {
        sources: sources(preset, config, set),
        no_recorded_parameters: no_recorded,
        allow_recorded_files: allow_files,
    }
}

/// A comparison: (`compare --parquet` IPC bytes if `table`, `compare --json`
/// text if `json`, warnings).
#[pyfunction]
#[pyo3(signature = (
    bag, measured, sources, *, predicted=None, replay=None, unit=None, sensitivity=None,
    sample_rate=None, predicted_sample_rate=None, speed=None, tacho_pulses=None,
    tacho_sample_rate=None, speed_unit=None, torque=None, harmonics=None, revolutions=None,
    max_speed_variation=None, max_delay=None, speed_bin=None, torque_bin=None,
    table=true, json=false
))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn compare_bag<'py>(
    py: Python<'py>,
    bag: PathBuf,
    measured: String,
    sources: SourcesArg,
    predicted: Option<String>,
    replay: Option<String>,
    unit: Option<String>,
    sensitivity: Option<f64>,
    sample_rate: Option<f64>,
    predicted_sample_rate: Option<f64>,
    speed: Option<String>,
    tacho_pulses: Option<f64>,
    tacho_sample_rate: Option<f64>,
    speed_unit: Option<String>,
    torque: Option<String>,
    harmonics: Option<i64>,
    revolutions: Option<i64>,
    max_speed_variation: Option<f64>,
    max_delay: Option<f64>,
    speed_bin: Option<f64>,
    torque_bin: Option<f64>,
    table: bool,
    json: bool,
) -> PyResult<(Option<Bound<'py, PyBytes>>, Option<String>, Vec<String>)> {
    let d = Settings::new(measured);
    let settings = Settings {
        predicted,
        replay,
        unit: unit.unwrap_or(d.unit.clone()),
        sensitivity: sensitivity.unwrap_or(d.sensitivity),
        sample_rate,
        predicted_sample_rate,
        speed,
        tacho_pulses,
        tacho_sample_rate,
        speed_unit: speed_unit.unwrap_or(d.speed_unit.clone()),
        torque,
        harmonics: harmonics.unwrap_or(d.harmonics),
        revolutions: revolutions.unwrap_or(d.revolutions),
        max_speed_variation: max_speed_variation.unwrap_or(d.max_speed_variation),
        max_delay: max_delay.unwrap_or(d.max_delay),
        speed_bin: speed_bin.unwrap_or(d.speed_bin),
        torque_bin: torque_bin.unwrap_or(d.torque_bin),
        ..d
    };
    let sources = recorded(sources);
    let ((batch, text), w) = detached(py, move |w| {
        let run = comparison::run(&bag, &settings, &sources, w)?;
        let batch = table.then(|| comparison::table(&run, &bag)).transpose()?;
        let text = json.then(|| run.report.to_json().to_string());
        Ok((batch, text))
    })?;
    let batch = batch.map(|b| bytes(py, &b)).transpose()?;
    Ok((batch, text, w))
}

/// The parameter set a comparison's prediction runs on (the bag's recorded
/// one with `replay`): (params_text, params_hash).
#[pyfunction]
fn compare_params(
    py: Python<'_>,
    bag: PathBuf,
    replay: bool,
    sources: SourcesArg,
) -> PyResult<Warned<(String, String)>> {
    let sources = recorded(sources);
    detached(py, move |w| {
        let (params, _) = sources.load_for(replay.then_some(bag.as_path()), w)?;
        let text = gearnoise_tables::provenance::params_text(&params);
        Ok((text, gearnoise_tables::params_hash(&params)))
    })
}

/// A replay: (summary JSON text, harmonic-report table IPC bytes, warnings).
#[pyfunction]
#[pyo3(signature = (bag, out, sources))]
#[allow(clippy::type_complexity)]
fn replay_bag<'py>(
    py: Python<'py>,
    bag: PathBuf,
    out: Option<PathBuf>,
    sources: SourcesArg,
) -> PyResult<(String, Bound<'py, PyBytes>, Vec<String>)> {
    let sources = recorded(sources);
    let ((summary, batch), w) = detached(py, move |w| {
        let run = replay::run(
            &bag,
            out.as_deref(),
            &sources,
            true,
            w,
            || Ok(()),
            |_, _| {},
        )?;
        let r = &run.report;
        let summary = serde_json::json!({
            "input_messages": run.inputs(),
            "inputs": r.inputs,
            "seconds": r.seconds,
            "wall_s": run.wall_s,
            "blocks": r.blocks,
            "harmonics": r.harmonics,
            "comparisons": r.comparisons,
            "measured_topic": r.measured_topic,
            "rejected": r.rejected,
            "parameters": run.parameters,
            "params_hash": gearnoise_tables::params_hash(&run.params),
            "notes": replay::notes(&run),
            "bag": r.bag.as_ref().map(|b| serde_json::json!({
                "dir": b.dir.display().to_string(),
                "messages": b.metadata.message_count,
            })),
        });
        let batch = run.table.expect("tabulated");
        Ok((summary.to_string(), batch))
    })?;
    Ok((summary, bytes(py, &batch)?, w))
}

/// A recorded topic (or `TOPIC:FIELD`) as IPC bytes.
#[pyfunction]
fn read_bag<'py>(py: Python<'py>, bag: PathBuf, topic: String) -> PyResult<Bound<'py, PyBytes>> {
    let (batch, _) = detached(py, move |_| gearnoise_tables::topic_table(&bag, &topic))?;
    bytes(py, &batch)
}

/// Writes a known-answer comparison bag (gearnoise-fixtures): the model on
/// the plateaus (speed rpm, torque N·m, length s) with the parameters `set`
/// as `/gearnoise/vibration` (recorded with those parameters), and a measured
/// `/rig/accel` VibrationBlock stream: the model with `set` then
/// `measured_set`, harmonic gains (n, dB), `delay` samples late, noise of
/// `noise_fraction` × its RMS; every time `start_ns` ns after the epoch.
/// Returns the number of messages written.
#[pyfunction]
#[pyo3(signature = (path, plateaus, set, measured_set, gains_db, delay, noise_fraction, seed, start_ns))]
#[allow(clippy::too_many_arguments)]
fn synthetic_bag(
    py: Python<'_>,
    path: PathBuf,
    plateaus: Vec<(f64, f64, f64)>,
    set: Vec<String>,
    measured_set: Vec<String>,
    gains_db: Vec<(usize, f64)>,
    delay: usize,
    noise_fraction: f64,
    seed: u64,
    start_ns: u64,
) -> PyResult<u64> {
    use gearnoise_fixtures as fx;
    let (n, _) = detached(py, move |w| {
        let params = sources(
            gearnoise_commands::sources::DEFAULT_PRESET.into(),
            vec![],
            set.clone(),
        )
        .load(w)?;
        let mut all = set;
        all.extend(measured_set);
        let measured_params = sources(
            gearnoise_commands::sources::DEFAULT_PRESET.into(),
            vec![],
            all,
        )
        .load(w)?;
        let plateaus: Vec<fx::Plateau> = plateaus
            .into_iter()
            .map(|(speed_rpm, torque_nm, seconds)| fx::Plateau {
                speed_rpm,
                torque_nm,
                seconds,
            })
            .collect();
        let run = fx::known_answer(
            &measured_params,
            &plateaus,
            &gains_db,
            delay,
            noise_fraction,
            seed,
        )?;
        let total: f64 = plateaus.iter().map(|p| p.seconds).sum();
        let settings = gearnoise_session::pipeline::PipelineSettings::default();
        let predicted = fx::model_blocks(&params, &run.drive, total, settings)?;
        let topic = fx::MeasuredTopic::VibrationBlock("/rig/accel".into());
        let style = fx::BagStyle {
            slim: true,
            compression_level: 3,
        };
        let bag = fx::write_bag_recording_at(
            &path,
            start_ns,
            &run.drive,
            &predicted,
            (&run.measured, &topic, 0.0),
            style,
            Some(&params),
        )?;
        Ok(bag.metadata.message_count)
    })?;
    Ok(n)
}

#[pymodule]
fn _gearnoise(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("GearnoiseError", m.py().get_type::<GearnoiseError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(analyze_json, m)?)?;
    m.add_function(wrap_pyfunction!(analyze_table, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_table, m)?)?;
    m.add_function(wrap_pyfunction!(compare_bag, m)?)?;
    m.add_function(wrap_pyfunction!(compare_params, m)?)?;
    m.add_function(wrap_pyfunction!(replay_bag, m)?)?;
    m.add_function(wrap_pyfunction!(read_bag, m)?)?;
    m.add_function(wrap_pyfunction!(synthetic_bag, m)?)?;
    Ok(())
}

//! `replay`: the model on a recorded run's inputs, optionally into a new bag,
//! and the summary the CLI prints.

use std::path::Path;
use std::time::Instant;

use gearnoise_core::config::ParamSet;
use gearnoise_messages::HarmonicSpl;
use gearnoise_session::error::Result;
use gearnoise_session::session::recorded_params::RecordSource;
use gearnoise_session::session::replay::{
    open_for_replay, replay_with, LiveReplay, ReplayOptions, ReplayReport,
};
use gearnoise_session::session::Output;
use gearnoise_tables::{replay_table, Provenance, RecordBatch};

use crate::sources::RecordedSources;

/// A finished replay.
#[derive(Debug, Clone)]
pub struct Replayed {
    /// Counts, the span replayed and the bag written.
    pub report: ReplayReport,
    /// The parameters the model ran on.
    pub params: ParamSet,
    /// Which copy of the bag's record was applied (None: the preset).
    pub recorded: Option<RecordSource>,
    /// Where the parameters came from ([`RecordedSources::describe`]).
    pub parameters: String,
    /// The harmonic reports produced, in order (kept when asked for).
    pub reports: Vec<HarmonicSpl>,
    /// The table of `replay --parquet` (docs/parquet.md), when asked for.
    pub table: Option<RecordBatch>,
    /// Wall time of the replay, s.
    pub wall_s: f64,
}

impl Replayed {
    /// Input messages replayed, over all topics.
    pub fn inputs(&self) -> u64 {
        self.report.inputs.values().sum()
    }
}

/// Replays the bag at `input` with its parameters per `sources`, into a new
/// bag at `out` if given. With `tabulate` the harmonic reports are kept and
/// tabulated. `before` runs once the parameters are known, before any work
/// (the CLI checks its `--parquet` destination there); `progress(done,
/// total)` is called every 64 messages.
pub fn run(
    input: &Path,
    out: Option<&Path>,
    sources: &RecordedSources,
    tabulate: bool,
    warnings: &mut Vec<String>,
    before: impl FnOnce() -> Result<()>,
    progress: impl FnMut(u64, u64),
) -> Result<Replayed> {
    let to = Targets { out, live: None };
    run_to(input, to, sources, tabulate, warnings, before, progress)
}

/// Where a replay goes: a new bag, and a live view (paced).
pub struct Targets<'a> {
    pub out: Option<&'a Path>,
    pub live: Option<LiveReplay<'a>>,
}

/// [`run`] into [`Targets`].
pub fn run_to(
    input: &Path,
    to: Targets<'_>,
    sources: &RecordedSources,
    tabulate: bool,
    warnings: &mut Vec<String>,
    before: impl FnOnce() -> Result<()>,
    progress: impl FnMut(u64, u64),
) -> Result<Replayed> {
    let start = Instant::now();
    let reader = open_for_replay(input)?;
    let (params, recorded) = sources.load_for_open(&reader, input, warnings)?;
    before()?;
    let mut reports = Vec::new();
    let options = ReplayOptions {
        out: to.out,
        clock: None,
        live: to.live,
    };
    let report = replay_with(
        &reader,
        input,
        &params,
        options,
        |e| {
            if let (true, Output::Harmonics(h)) = (tabulate, &e.output) {
                reports.push(h.clone());
            }
        },
        progress,
    )?;
    let wall_s = start.elapsed().as_secs_f64();
    let table = if tabulate {
        let provenance = Provenance::of_open_bag("replay", input, &reader);
        Some(replay_table(&reports, &params, &provenance)?)
    } else {
        None
    };
    Ok(Replayed {
        report,
        parameters: sources.describe(recorded),
        params,
        recorded,
        reports,
        table,
        wall_s,
    })
}

/// The lines the CLI prints about the live comparison and rejected inputs
/// (after the first line and the parameters).
pub fn notes(r: &Replayed) -> Vec<String> {
    let mut lines = Vec::new();
    let compare = r.params.typed().compare;
    match (&r.report.measured_topic, &compare.measured_topic) {
        (Some(topic), _) => lines.push(format!(
            "live comparison: {} comparisons of {topic}",
            r.report.comparisons
        )),
        (None, Some(wanted)) => lines.push(format!(
            "live comparison: no topic {wanted} of type {} in the bag, nothing compared \
             (--set compare.measured_topic=NAME names the recorded one)",
            compare.measured_type.word()
        )),
        (None, None) => {}
    }
    for (field, n) in &r.report.rejected {
        lines.push(format!("rejected {field}: {n}"));
    }
    lines
}

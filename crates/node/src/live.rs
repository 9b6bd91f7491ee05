//! The node's loop: DDS readers → stamp with the node clock → session → publish, record,
//! diagnostics at 1 Hz, rejections on `/rosout`. Paced by the wall clock or `/clock`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::dds::rustdds::mio1::{Events, Poll};
use ros2_client::ros2::LogLevel;
use ros2_client::{rosout, Node, NodeName};

use super::endpoints::{drain, Readers, Writers};
use super::params::node_options;
use super::ros_args::RosArgs;
use super::topics::{wall_ns, SpinnerThread};
use super::DdsEnv;
use crate::config::ParamSet;
use crate::diagnostics::{annotate, annotate_live, report, LoopStats};
use crate::error::{NodeError, Result};
use crate::messages::{Clock, Time};
use crate::recording::BagSummary;
use crate::session::compare::{CompareConfig, MeasuredStats};
use crate::session::parameter_events::live_changes;
use crate::session::record::{RecordTap, SessionRecorder, TapStats};
use crate::session::topics::TopicNames;
use crate::session::{Emitted, Input, Received, Session, SessionSettings};
use gearnoise_core::error::Error as ModelError;

/// Default node name.
pub const NODE_NAME: &str = "gearnoise";
/// Diagnostics period (wall time).
const DIAGNOSTICS_PERIOD: Duration = Duration::from_secs(1);
/// Longest wait of one loop turn (also how soon a stop signal is noticed).
const MAX_WAIT: Duration = Duration::from_millis(50);
/// At most this many rejections per diagnostics period are logged on /rosout.
const MAX_LOGGED_REJECTIONS: u64 = 10;

/// What a node run did.
#[derive(Debug, Clone, Default)]
pub struct NodeSummary {
    pub blocks: u64,
    pub received: u64,
    pub published: u64,
    pub publish_failures: u64,
    pub recording: Option<BagSummary>,
}

/// The topic names after `--ros-args` remaps.
pub fn resolved_names(ros: &RosArgs) -> TopicNames {
    TopicNames::default().map(|t| ros.resolve_topic(t))
}

/// Runs the node until `stop` is set (by SIGINT/SIGTERM), then finishes the recording.
/// With `tap` (the live view) every recorded message goes there too, recording or not,
/// and its counters are on `/diagnostics`.
///
/// The steps: the session and the recording (no DDS yet, so a bad parameter or record
/// directory fails before the node appears), the node with its parameter services, its
/// readers and writers, then one [`Live::turn`] per wake-up until `stop`.
pub fn run(
    params: ParamSet,
    ros: &RosArgs,
    env: DdsEnv,
    stop: Arc<AtomicBool>,
    tap: Option<Box<dyn RecordTap>>,
) -> Result<NodeSummary> {
    let typed = params.typed();
    let settings = SessionSettings::from_params(&typed)?;
    let block_s = settings.pipeline.block_samples as f64 / settings.pipeline.sample_rate_hz;
    let mut session = Session::new(&params)?;
    let names = resolved_names(ros);
    let sim_time = typed.use_sim_time;
    let compare = session.compare_config().cloned();
    let measured_topic = compare.as_ref().map(|c| ros.resolve_topic(&c.topic));
    let node_name = node_name(ros)?;
    let fqn = node_name.fully_qualified_name();
    session.set_node_name(Some(fqn.clone()));
    let measured = compare.as_ref().zip(measured_topic.as_deref());
    let recorder = open_recorder(&params, &names, &fqn, measured, tap)?;

    let context = env.context()?;
    let (changes_tx, changes) = mpsc::channel::<ParamSet>();
    let mut node = context
        .new_node(node_name, node_options(&params, changes_tx))
        .map_err(|e| NodeError::dds("creating the node", e))?;
    let measured = match (&compare, &measured_topic) {
        (Some(c), Some(topic)) => Some((c, topic.as_str())),
        _ => None,
    };
    let mut readers = Readers::subscribe(&mut node, &names, sim_time, measured)?;
    let writers = Writers::create(&mut node, &names, compare.is_some())?;
    let spinner = SpinnerThread::start(&mut node)?;
    let mut poll = Poll::new().map_err(|e| NodeError::dds("poll", e))?;
    readers.register(&poll)?;

    let mut live = Live {
        session,
        recorder,
        readers,
        writers,
        changes,
        live_params: params,
        fqn,
        sim_time,
        block_s,
        summary: NodeSummary::default(),
        stats: LoopStats::default(),
        period: Period::starting(),
        sim_now: None,
        held: Vec::new(),
        result: Ok(()),
    };
    let mut events = Events::with_capacity(16);
    while !stop.load(Ordering::Relaxed) {
        if let Err(e) = poll.poll(&mut events, Some(live.wait())) {
            if e.kind() != std::io::ErrorKind::Interrupted {
                live.result = Err(NodeError::dds("poll", e));
                break;
            }
        }
        if !live.turn(&node) {
            break;
        }
    }
    spinner.stop(&node);
    live.finish()
}

/// The fully qualified node name from `__node` / `__ns` (default [`NODE_NAME`] in `/`).
fn node_name(ros: &RosArgs) -> Result<NodeName> {
    let name = ros
        .node_name
        .clone()
        .unwrap_or_else(|| NODE_NAME.to_string());
    NodeName::new(&ros.namespace(), &name).map_err(|e| {
        ModelError::invalid(
            "__node/__ns",
            format!("{}/{name}", ros.namespace()),
            format!("a ROS 2 node name ({e:?})"),
        )
        .into()
    })
}

/// The session's recording when `record.dir` is set (and its live view with `tap`):
/// the node's topics, `/clock` in sim time, and with a live comparison its output and
/// the measured topic (`measured`: the comparison and its remapped topic).
fn open_recorder(
    params: &ParamSet,
    names: &TopicNames,
    fqn: &str,
    measured: Option<(&CompareConfig, &str)>,
    tap: Option<Box<dyn RecordTap>>,
) -> Result<Option<SessionRecorder>> {
    let typed = params.typed();
    if typed.record.dir.is_none() && tap.is_none() {
        return Ok(None);
    }
    let dir = typed.record.dir.as_deref();
    let mut rec = SessionRecorder::open(dir, tap, params, names, Some(fqn))?;
    if typed.use_sim_time {
        rec.add_clock(&names.clock)?;
    }
    if let Some((c, topic)) = measured {
        rec.add_comparison(&names.comparison)?;
        rec.add_measured(topic, &c.type_name)?;
    }
    Ok(Some(rec))
}

/// The current diagnostics period (wall time).
struct Period {
    start: Instant,
    /// Model time at its start, ns (None before the first block).
    model_at_start: Option<u64>,
    /// Rejections logged on `/rosout` in it.
    logged: u64,
    /// The measured stream's counters at the last report.
    measured_reported: MeasuredStats,
    /// The live view's counters at the last report.
    live_reported: TapStats,
}

impl Period {
    fn starting() -> Self {
        Period {
            start: Instant::now(),
            model_at_start: None,
            logged: 0,
            measured_reported: MeasuredStats::default(),
            live_reported: TapStats::default(),
        }
    }
}

/// The running node between its DDS endpoints: what one turn of the loop reads and
/// changes.
struct Live {
    session: Session,
    recorder: Option<SessionRecorder>,
    readers: Readers,
    writers: Writers,
    /// Accepted live parameter changes (from the parameter services).
    changes: mpsc::Receiver<ParamSet>,
    /// The parameters as last changed.
    live_params: ParamSet,
    /// Fully qualified node name.
    fqn: String,
    sim_time: bool,
    /// Block duration, s.
    block_s: f64,
    summary: NodeSummary,
    stats: LoopStats,
    period: Period,
    /// Latest `/clock` time, ns (sim time only).
    sim_now: Option<u64>,
    /// Inputs taken in this turn, not yet received by the session.
    held: Vec<Input>,
    /// The last recording error; the loop stops at the end of a turn that had one.
    result: Result<()>,
}

impl Live {
    /// The node clock, ns: the wall clock, or the latest `/clock` (None before the first).
    fn now(&self) -> Option<u64> {
        if self.sim_time {
            self.sim_now
        } else {
            Some(wall_ns())
        }
    }

    /// How long to wait for input: until the next block's end (wall clock), at most
    /// [`MAX_WAIT`] and not past the end of the diagnostics period.
    fn wait(&self) -> Duration {
        match (self.sim_time, self.now(), self.session.next_due_ns()) {
            (false, Some(now), Some(due)) => Duration::from_nanos(due.saturating_sub(now)),
            _ => MAX_WAIT,
        }
        .min(MAX_WAIT)
        .min(DIAGNOSTICS_PERIOD.saturating_sub(self.period.start.elapsed()))
    }

    /// Keeps a recording error (the loop stops at the end of the turn).
    fn keep<E: Into<NodeError>>(&mut self, r: std::result::Result<(), E>) {
        if let Err(e) = r {
            self.result = Err(e.into());
        }
    }

    /// One turn after a wake-up: take what arrived, hand it to the session at the node
    /// clock's now, publish what it computed, log its rejections, report diagnostics when
    /// due. False when it is time to stop (an error).
    fn turn(&mut self, node: &Node) -> bool {
        self.take_clock();
        self.take_inputs();
        let Some(now) = self.now() else {
            return true; // sim time: inputs wait for the first /clock
        };
        self.receive_held(now);
        self.receive_parameter_changes(now);
        self.advance_and_publish(now);
        self.log_rejections(node);
        if self.period.start.elapsed() >= DIAGNOSTICS_PERIOD {
            self.report_diagnostics(now);
        }
        if let Some(rec) = self.recorder.as_mut() {
            let r = rec.flush_due(now);
            self.keep(r);
        }
        self.result.is_ok()
    }

    /// Advances the sim clock to each `/clock` message (never back), recording them.
    fn take_clock(&mut self) {
        let Some(c) = &self.readers.clock else { return };
        let (sim_now, recorder, result) = (&mut self.sim_now, &mut self.recorder, &mut self.result);
        drain(c, &mut self.stats, |m: Clock| {
            let t = m.clock.as_nanos().max(0) as u64;
            let now = sim_now.map_or(t, |s| s.max(t));
            *sim_now = Some(now);
            if let Some(rec) = recorder.as_mut() {
                if let Err(e) = rec.clock(&m, now) {
                    *result = Err(e.into());
                }
            }
        });
    }

    /// Takes every waiting input message (and measured message) into `held`.
    fn take_inputs(&mut self) {
        let (r, held) = (&self.readers, &mut self.held);
        drain(&r.shaft, &mut self.stats, |m| held.push(Input::Shaft(m)));
        drain(&r.joint, &mut self.stats, |m| held.push(Input::Joint(m)));
        drain(&r.profile, &mut self.stats, |m| {
            held.push(Input::Profile(m))
        });
        if let Some(sub) = &r.measured {
            let session = &mut self.session;
            sub.drain(|m| match m {
                Ok(m) => held.push(Input::Measured(m)),
                Err(why) => session.undecodable_measured(&why),
            });
        }
    }

    /// Records `r` and hands it to the session.
    fn receive(&mut self, r: Received) {
        if let Some(rec) = self.recorder.as_mut() {
            let result = rec.input(&r);
            self.keep(result);
        }
        self.session.receive(r);
    }

    /// Stamps the held inputs with `now` and hands them to the session.
    fn receive_held(&mut self, now: u64) {
        let held = std::mem::take(&mut self.held);
        for input in held {
            self.summary.received += 1;
            self.receive(Received {
                receive_ns: now,
                input,
            });
        }
    }

    /// An accepted change of a live parameter is an input like the others: applied in
    /// receive order, and recorded, so that a replay applies it at the same instant.
    fn receive_parameter_changes(&mut self, now: u64) {
        while let Ok(next) = self.changes.try_recv() {
            let stamp = Time::from_nanos(now as i64);
            if let Some(event) = live_changes(&self.fqn, stamp, &self.live_params, &next) {
                self.receive(Received {
                    receive_ns: now,
                    input: Input::Parameters(event),
                });
            }
            self.live_params = next;
        }
    }

    /// Lets the session compute every block due at `now`, times it, and publishes and
    /// records its outputs.
    fn advance_and_publish(&mut self, now: u64) {
        let before = self.session.health();
        let mut out: Vec<Emitted> = Vec::new();
        let t = Instant::now();
        self.session.advance_to(now, |e| out.push(e));
        let took = t.elapsed();
        let after = self.session.health();
        let computed = (after.blocks + after.stale_blocks) - (before.blocks + before.stale_blocks);
        self.stats.computed(computed, took);
        if let Some(last) = out.last() {
            if now.saturating_sub(last.at_ns) as f64 * 1e-9 > self.block_s {
                self.stats.overruns += 1;
            }
        }
        self.period.model_at_start = self.period.model_at_start.or(before.model_time_ns);
        for e in &out {
            if self.writers.publish(e) {
                self.summary.published += 1;
            } else {
                self.summary.publish_failures += 1;
            }
            if let Some(rec) = self.recorder.as_mut() {
                let r = rec.output(e, now);
                self.keep(r);
            }
        }
    }

    /// Counts the session's rejections; logs the first [`MAX_LOGGED_REJECTIONS`] of the
    /// period on `/rosout`.
    fn log_rejections(&mut self, node: &Node) {
        for r in self.session.take_rejections() {
            self.stats.rejected += 1;
            if self.period.logged < MAX_LOGGED_REJECTIONS {
                rosout!(
                    *node,
                    LogLevel::Warn,
                    "rejected {} input: {}: {}",
                    r.topic_kind,
                    r.field,
                    r.reason
                );
                self.period.logged += 1;
            }
            self.stats.last_rejection = Some(r);
        }
    }

    /// Publishes and records the period's `/diagnostics` report at `now`; starts the next
    /// period.
    fn report_diagnostics(&mut self, now: u64) {
        let health = self.session.health();
        self.stats.wall = self.period.start.elapsed();
        self.stats.model_s = match (self.period.model_at_start, health.model_time_ns) {
            (Some(a), Some(b)) => b.saturating_sub(a) as f64 * 1e-9,
            _ => 0.0,
        };
        let mut d = report(
            Time::from_nanos(now as i64),
            &health,
            &self.stats,
            self.block_s,
        );
        if let Some(measured) = &health.measured {
            annotate(&mut d, measured, &mut self.period.measured_reported);
        }
        if let Some(live) = self.recorder.as_ref().and_then(|r| r.tap_stats()) {
            annotate_live(&mut d, &live, &mut self.period.live_reported);
        }
        let _ = self.writers.diagnostics.publish(d.clone());
        if let Some(rec) = self.recorder.as_mut() {
            let r = rec.diagnostics(&d, now);
            self.keep(r);
        }
        self.stats.next_period();
        self.period.logged = 0;
        self.period.start = Instant::now();
        self.period.model_at_start = health.model_time_ns;
    }

    /// What the run did, with the recording finished.
    fn finish(self) -> Result<NodeSummary> {
        let mut summary = self.summary;
        summary.blocks = self.session.health().blocks;
        if let Some(rec) = self.recorder {
            summary.recording = rec.close()?;
        }
        self.result.map(|()| summary)
    }
}

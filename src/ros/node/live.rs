//! The node's loop: DDS readers → stamp with the node clock → session → publish, record,
//! diagnostics at 1 Hz, rejections on `/rosout`. Paced by the wall clock or `/clock`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::dds::rustdds::mio1::{Events, Interest, Poll, Token};
use ros2_client::ros2::LogLevel;
use ros2_client::{rosout, NodeName, Subscription};

use super::compare::{annotate, MeasuredSubscription};
use super::diagnostics::{report, LoopStats};
use super::params::node_options;
use super::ros_args::RosArgs;
use super::topics::{publisher, subscription, wall_ns, SpinnerThread};
use super::DdsEnv;
use crate::config::ParamSet;
use crate::error::{Error, Result};
use crate::messages::{
    Clock, HarmonicComparison, HarmonicSpl, JointState, ShaftState, SurfaceProfile, Time,
    VibrationBlock,
};
use crate::recording::BagSummary;
use crate::session::compare::{CompareConfig, MeasuredStats};
use crate::session::parameter_events::live_changes;
use crate::session::record::SessionRecorder;
use crate::session::topics::{self as qos, TopicNames};
use crate::session::{Emitted, Input, Output, Received, Session, SessionSettings};

/// Default node name.
pub const NODE_NAME: &str = "gearnoise";
/// Diagnostics period (wall time).
const DIAGNOSTICS_PERIOD: Duration = Duration::from_secs(1);
/// Longest wait of one loop turn (also how soon a stop signal is noticed).
const MAX_WAIT: Duration = Duration::from_millis(50);
/// At most this many rejections per diagnostics period are logged on /rosout.
const MAX_LOGGED_REJECTIONS: u64 = 10;

/// What a node run did.
#[derive(Debug, Clone)]
pub struct NodeSummary {
    pub blocks: u64,
    pub received: u64,
    pub published: u64,
    pub publish_failures: u64,
    pub recording: Option<BagSummary>,
}

/// The topic names after `--ros-args` remaps.
pub fn resolved_names(ros: &RosArgs) -> TopicNames {
    let d = TopicNames::default();
    TopicNames {
        shaft_state: ros.resolve_topic(&d.shaft_state),
        joint_states: ros.resolve_topic(&d.joint_states),
        surface_profile: ros.resolve_topic(&d.surface_profile),
        vibration: ros.resolve_topic(&d.vibration),
        harmonics: ros.resolve_topic(&d.harmonics),
        comparison: ros.resolve_topic(&d.comparison),
        diagnostics: ros.resolve_topic(&d.diagnostics),
        clock: ros.resolve_topic(&d.clock),
        parameter_events: ros.resolve_topic(&d.parameter_events),
    }
}

/// Takes every message there is (readiness is edge-triggered); counts in `stats` those
/// that could not be decoded (at most 10,000 per call, so a flood cannot hold the loop).
fn drain<M: serde::de::DeserializeOwned + 'static>(
    sub: &Subscription<M>,
    stats: &mut LoopStats,
    mut f: impl FnMut(M),
) {
    let mut bad = 0;
    let mut why = None;
    loop {
        match sub.take() {
            Ok(Some((m, _))) => f(m),
            Ok(None) => break,
            Err(e) if bad < 10_000 => {
                bad += 1;
                why = Some(e.to_string());
            }
            Err(_) => break,
        }
    }
    stats.undecodable_messages(bad, why);
}

/// Runs the node until `stop` is set (by SIGINT/SIGTERM), then finishes the recording.
pub fn run(
    params: ParamSet,
    ros: &RosArgs,
    env: DdsEnv,
    stop: Arc<AtomicBool>,
) -> Result<NodeSummary> {
    let typed = params.typed();
    let settings = SessionSettings::from_params(&typed)?;
    let block_s = settings.pipeline.block_samples as f64 / settings.pipeline.sample_rate_hz;
    let mut session = Session::new(&params)?;
    let names = resolved_names(ros);
    let sim_time = typed.use_sim_time;
    let compare: Option<CompareConfig> = session.compare_config().cloned();
    let name = ros
        .node_name
        .clone()
        .unwrap_or_else(|| NODE_NAME.to_string());
    let node_name = NodeName::new(&ros.namespace(), &name).map_err(|e| {
        Error::invalid(
            "__node/__ns",
            format!("{}/{name}", ros.namespace()),
            format!("a ROS 2 node name ({e:?})"),
        )
    })?;
    let fqn = node_name.fully_qualified_name();
    session.set_node_name(Some(fqn.clone()));
    let mut recorder = match &typed.record.dir {
        None => None,
        Some(record_dir) => Some(SessionRecorder::create(
            record_dir,
            &params,
            &names,
            Some(&fqn),
        )?),
    };
    if let Some(rec) = recorder.as_mut().filter(|_| sim_time) {
        rec.add_clock(&names.clock)?;
    }
    if let (Some(rec), Some(c)) = (recorder.as_mut(), &compare) {
        rec.add_comparison(&names.comparison)?;
        rec.add_measured(&ros.resolve_topic(&c.topic), &c.type_name)?;
    }

    let context = env.context()?;
    let (changes_tx, changes_rx) = mpsc::channel::<ParamSet>();
    let mut node = context
        .new_node(node_name, node_options(&params, changes_tx))
        .map_err(|e| Error::dds("creating the node", e))?;

    let mut shaft =
        subscription::<ShaftState>(&mut node, &names.shaft_state, qos::shaft_state_qos())?;
    let mut joint =
        subscription::<JointState>(&mut node, &names.joint_states, qos::joint_states_qos())?;
    let mut profile = subscription::<SurfaceProfile>(
        &mut node,
        &names.surface_profile,
        qos::surface_profile_qos(),
    )?;
    let mut clock_sub = if sim_time {
        Some(subscription::<Clock>(
            &mut node,
            &names.clock,
            qos::clock_qos(),
        )?)
    } else {
        None
    };
    let vib_pub = publisher::<VibrationBlock>(&mut node, &names.vibration, qos::vibration_qos())?;
    let harm_pub = publisher::<HarmonicSpl>(&mut node, &names.harmonics, qos::harmonics_qos())?;
    let diag_pub = publisher::<crate::messages::DiagnosticArray>(
        &mut node,
        &names.diagnostics,
        qos::diagnostics_qos(),
    )?;
    let mut comparing = match &compare {
        Some(c) => Some((
            MeasuredSubscription::new(&mut node, &ros.resolve_topic(&c.topic), c)?,
            publisher::<HarmonicComparison>(&mut node, &names.comparison, qos::comparison_qos())?,
        )),
        None => None,
    };
    // Bad measured messages at the last diagnostics report.
    let mut measured_reported = MeasuredStats::default();
    let spinner = SpinnerThread::start(&mut node)?;

    let mut poll = Poll::new().map_err(|e| Error::dds("poll", e))?;
    let reg =
        |poll: &Poll, s: &mut dyn ros2_client::dds::rustdds::mio1::event::Source, t: usize| {
            poll.registry()
                .register(s, Token(t), Interest::READABLE)
                .map_err(|e| Error::dds("registering a reader", e))
        };
    reg(&poll, &mut shaft, 0)?;
    reg(&poll, &mut joint, 1)?;
    reg(&poll, &mut profile, 2)?;
    if let Some(c) = clock_sub.as_mut() {
        reg(&poll, c, 3)?;
    }
    if let Some((m, _)) = comparing.as_mut() {
        reg(&poll, m.source(), 4)?;
    }
    let mut events = Events::with_capacity(16);

    let mut summary = NodeSummary {
        blocks: 0,
        received: 0,
        published: 0,
        publish_failures: 0,
        recording: None,
    };
    let mut stats = LoopStats::default();
    let mut period_start = Instant::now();
    let mut model_at_period_start: Option<u64> = None;
    let mut sim_now: Option<u64> = None;
    let mut held: Vec<Input> = Vec::new();
    let mut live_params = params.clone();
    let mut logged = 0u64;
    let mut result: Result<()> = Ok(());

    while !stop.load(Ordering::Relaxed) {
        // Wait for input or the next block's end.
        let now = if sim_time { sim_now } else { Some(wall_ns()) };
        let wait = match (sim_time, now, session.next_due_ns()) {
            (false, Some(now), Some(due)) => Duration::from_nanos(due.saturating_sub(now)),
            _ => MAX_WAIT,
        }
        .min(MAX_WAIT)
        .min(DIAGNOSTICS_PERIOD.saturating_sub(period_start.elapsed()));
        if let Err(e) = poll.poll(&mut events, Some(wait)) {
            if e.kind() != std::io::ErrorKind::Interrupted {
                result = Err(Error::dds("poll", e));
                break;
            }
        }
        if let Some(c) = &clock_sub {
            drain(c, &mut stats, |m: Clock| {
                let t = m.clock.as_nanos().max(0) as u64;
                let now = sim_now.map_or(t, |s| s.max(t));
                sim_now = Some(now);
                if let Some(rec) = recorder.as_mut() {
                    if let Err(e) = rec.clock(&m, now) {
                        result = Err(e);
                    }
                }
            });
        }
        drain(&shaft, &mut stats, |m| held.push(Input::Shaft(m)));
        drain(&joint, &mut stats, |m| held.push(Input::Joint(m)));
        drain(&profile, &mut stats, |m| held.push(Input::Profile(m)));
        if let Some((sub, _)) = &comparing {
            sub.drain(|m| match m {
                Ok(m) => held.push(Input::Measured(m)),
                Err(why) => session.undecodable_measured(&why),
            });
        }
        let now = if sim_time { sim_now } else { Some(wall_ns()) };
        let Some(now) = now else { continue }; // sim time: inputs wait for the first /clock
        for input in held.drain(..) {
            let r = Received {
                receive_ns: now,
                input,
            };
            summary.received += 1;
            if let Some(rec) = recorder.as_mut() {
                if let Err(e) = rec.input(&r) {
                    result = Err(e);
                }
            }
            session.receive(r);
        }
        // An accepted change of a live parameter is an input like the others:
        // applied in receive order, and recorded, so that a replay applies it
        // at the same instant.
        for next in changes_rx.try_iter() {
            let stamp = Time::from_nanos(now as i64);
            if let Some(event) = live_changes(&fqn, stamp, &live_params, &next) {
                let r = Received {
                    receive_ns: now,
                    input: Input::Parameters(event),
                };
                if let Some(rec) = recorder.as_mut() {
                    if let Err(e) = rec.input(&r) {
                        result = Err(e);
                    }
                }
                session.receive(r);
            }
            live_params = next;
        }

        let before = session.health();
        let mut out: Vec<Emitted> = Vec::new();
        let t = Instant::now();
        session.advance_to(now, |e| out.push(e));
        let took = t.elapsed();
        let after = session.health();
        let computed = (after.blocks + after.stale_blocks) - (before.blocks + before.stale_blocks);
        stats.computed(computed, took);
        if let Some(last) = out.last() {
            if now.saturating_sub(last.at_ns) as f64 * 1e-9 > block_s {
                stats.overruns += 1;
            }
        }
        model_at_period_start = model_at_period_start.or(before.model_time_ns);
        for e in &out {
            let ok = match &e.output {
                Output::Vibration(m) => vib_pub.publish(m.clone()).is_ok(),
                Output::Harmonics(m) => harm_pub.publish(m.clone()).is_ok(),
                Output::Comparison(m) => comparing
                    .as_ref()
                    .is_some_and(|(_, p)| p.publish(m.clone()).is_ok()),
            };
            if ok {
                summary.published += 1;
            } else {
                summary.publish_failures += 1;
            }
            if let Some(rec) = recorder.as_mut() {
                if let Err(err) = rec.output(e, now) {
                    result = Err(err);
                }
            }
        }
        for r in session.take_rejections() {
            stats.rejected += 1;
            if logged < MAX_LOGGED_REJECTIONS {
                rosout!(
                    node,
                    LogLevel::Warn,
                    "rejected {} input: {}: {}",
                    r.topic_kind,
                    r.field,
                    r.reason
                );
                logged += 1;
            }
            stats.last_rejection = Some(r);
        }
        if period_start.elapsed() >= DIAGNOSTICS_PERIOD {
            let health = session.health();
            stats.wall = period_start.elapsed();
            stats.model_s = match (model_at_period_start, health.model_time_ns) {
                (Some(a), Some(b)) => b.saturating_sub(a) as f64 * 1e-9,
                _ => 0.0,
            };
            let mut d = report(Time::from_nanos(now as i64), &health, &stats, block_s);
            if let Some(measured) = &health.measured {
                annotate(&mut d, measured, &mut measured_reported);
            }
            let _ = diag_pub.publish(d.clone());
            if let Some(rec) = recorder.as_mut() {
                if let Err(e) = rec.diagnostics(&d, now) {
                    result = Err(e);
                }
            }
            stats.next_period();
            logged = 0;
            period_start = Instant::now();
            model_at_period_start = health.model_time_ns;
        }
        if let Some(rec) = recorder.as_mut() {
            if let Err(e) = rec.flush_due(now) {
                result = Err(e);
            }
        }
        if result.is_err() {
            break;
        }
    }
    summary.blocks = session.health().blocks;
    spinner.stop(&node);
    if let Some(rec) = recorder {
        summary.recording = Some(rec.finish()?);
    }
    result.map(|()| summary)
}

//! `gearnoise play`: republish a bag's recorded inputs (ShaftState, JointState,
//! SurfaceProfile) on DDS with their original relative timing (scaled by a rate),
//! optionally with `/clock`.
//!
//! Without `/clock`, the header stamps are moved onto the wall clock by one mapping for the
//! whole run, fixed when playing starts: stamp = start + (recorded stamp − first log
//! time) / rate, so the stamps keep their recorded spacing (÷ rate) exactly, whatever the
//! jitter of the sends, and a receiver sees the recorded stamp-to-arrival offset (the
//! node's stamp-skew check passes). With `/clock`, stamps are kept and `/clock` carries the
//! recorded time (first log time + elapsed × rate) every 10 ms of wall time, at each
//! message's log time before it is sent, and for one second (recorded time) after the last.
//!
//! With a [`RecordTap`] (the live view), every message goes there too as published
//! (restamped, re-encoded), logged at its stamp mapping of its log time.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::{NodeName, NodeOptions, Publisher};

use super::topics::{advertise, wait_for_discovery, wall_ns, SpinnerThread};
use super::DdsEnv;
use crate::error::{NodeError, Result};
use crate::messages::{
    from_cdr_payload, to_cdr_payload, Clock, JointState, ShaftState, SurfaceProfile, Time,
};
use crate::recording::{BagReader, TopicSpec};
use crate::session::record::RecordTap;
use crate::session::topics as table;
use crate::session::InputKind;
use gearnoise_core::error::Error as ModelError;
use gearnoise_recording::RecordingError;

/// Options of [`play`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlayOptions {
    /// Playback speed: 2 = twice as fast (recorded time per wall time).
    pub rate: f64,
    /// Publish `/clock` and keep the stamps.
    pub clock: bool,
    /// Wait up to this long for a subscriber on each input topic before starting, s.
    pub wait_s: f64,
    /// Topic of `/clock`.
    pub clock_topic: String,
}

/// What [`play`] sent.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaySummary {
    /// Input messages republished, per topic.
    pub published: BTreeMap<String, u64>,
    /// Recorded time span played, s.
    pub recorded_s: f64,
    /// Input topics that had no subscriber when playing ended: their messages went nowhere
    /// (unless one matched for a while during playback).
    pub unheard: Vec<String>,
}

/// Accepted `--rate`: slower than 1/1000 a bag of seconds plays for hours.
pub const RATE_RANGE: (f64, f64) = (0.001, 1000.0);
/// Accepted `--wait`, s.
pub const WAIT_RANGE: (f64, f64) = (0.0, 600.0);

enum Pub {
    Shaft(Publisher<ShaftState>),
    Joint(Publisher<JointState>),
    Profile(Publisher<SurfaceProfile>),
}

impl Pub {
    fn subscribers(&self, node: &ros2_client::Node) -> usize {
        match self {
            Pub::Shaft(p) => p.get_subscription_count(node),
            Pub::Joint(p) => p.get_subscription_count(node),
            Pub::Profile(p) => p.get_subscription_count(node),
        }
    }
}

/// Recorded stamps onto the wall clock (without `/clock`): recorded time `log0` (the first
/// log time) is wall time `wall0`, and recorded spans are divided by `rate`. One mapping for
/// the whole run, so the stamps' spacing is the recorded one (÷ rate), to the ns at rate 1.
#[derive(Debug, Clone, Copy)]
struct Restamp {
    log0: u64,
    wall0: u64,
    rate: f64,
}

impl Restamp {
    fn apply(&self, t: Time) -> Time {
        let d = i128::from(t.as_nanos()) - i128::from(self.log0);
        let d = if self.rate == 1.0 {
            d
        } else {
            (d as f64 / self.rate).round() as i128
        };
        let ns = (i128::from(self.wall0) + d).clamp(i64::MIN.into(), i64::MAX.into());
        Time::from_nanos(ns as i64)
    }
}

/// Plays the inputs of the bag `input` (a bag directory or `.mcap`) until done or `stop`,
/// each message also to `tap` if given.
pub fn play(
    input: &Path,
    opts: &PlayOptions,
    env: DdsEnv,
    stop: Arc<AtomicBool>,
    mut tap: Option<Box<dyn RecordTap>>,
) -> Result<PlaySummary> {
    ModelError::check_in_range("--rate", opts.rate, RATE_RANGE)?;
    ModelError::check_in_range("--wait", opts.wait_s, WAIT_RANGE)?;
    let reader = BagReader::open(input)?;
    let context = env.context()?;
    let name = NodeName::new("/", "gearnoise_play").map_err(|e| NodeError::dds("node name", e))?;
    let mut node = context
        .new_node(name, NodeOptions::new().enable_rosout(false))
        .map_err(|e| NodeError::dds("creating the node", e))?;
    let mut pubs: BTreeMap<String, (Pub, usize)> = BTreeMap::new();
    for t in reader.topics() {
        // The input types as replay finds them (`pkg/msg/Type` or `pkg/Type`).
        let p = match InputKind::of_type(&t.type_name) {
            Some(InputKind::Shaft) => {
                Pub::Shaft(advertise(&mut node, &t.topic, &table::SHAFT_STATE)?)
            }
            Some(InputKind::Joint) => {
                Pub::Joint(advertise(&mut node, &t.topic, &table::JOINT_STATES)?)
            }
            Some(InputKind::Profile) => {
                Pub::Profile(advertise(&mut node, &t.topic, &table::SURFACE_PROFILE)?)
            }
            // The recorded node's own parameter changes: not republished (a
            // node under playback has its own parameters).
            Some(InputKind::Parameters) | None => continue,
        };
        if let Some(tap) = tap.as_mut() {
            tap.topic(&TopicSpec {
                topic: t.topic.clone(),
                type_name: t.type_name.clone(),
                schema_text: t.schema_text.clone(),
                qos_profiles: t.qos_profiles.clone(),
            });
        }
        let index = pubs.len();
        pubs.insert(t.topic.clone(), (p, index));
    }
    if pubs.is_empty() {
        return Err(RecordingError::new(
            input,
            None,
            format!(
                "no input topics ({}, {}, {})",
                table::SHAFT_STATE.type_name(),
                table::JOINT_STATES.type_name(),
                table::SURFACE_PROFILE.type_name()
            ),
        )
        .into());
    }
    let clock_pub = if opts.clock {
        Some(advertise(&mut node, &opts.clock_topic, &table::CLOCK)?)
    } else {
        None
    };
    let spinner = SpinnerThread::start(&mut node)?;
    // Discovery: wait for the receivers (the first samples would be lost otherwise),
    // and for a reader of the tap (a viewer) once it has the topics.
    let wait = Duration::from_secs_f64(opts.wait_s);
    if let Some(t) = tap.as_ref() {
        t.wait_for_reader(wait);
    }
    wait_for_discovery(wait, Some(&stop), || {
        pubs.values().all(|(p, _)| p.subscribers(&node) > 0)
    });

    let ends = Ends {
        clock: clock_pub.as_ref(),
        tap: tap.as_deref_mut(),
    };
    let result = send_all(&reader, input, opts, &pubs, ends, &stop);
    let result = result.map(|mut s| {
        s.unheard = pubs
            .iter()
            .filter(|(_, (p, _))| p.subscribers(&node) == 0)
            .map(|(t, _)| t.clone())
            .collect();
        s
    });
    spinner.stop(&node);
    result
}

/// Where [`send_all`] sends besides the inputs' publishers.
struct Ends<'a> {
    clock: Option<&'a Publisher<Clock>>,
    tap: Option<&'a mut (dyn RecordTap + 'static)>,
}

/// A published message to the tap (if any): its CDR, logged at `log_ns`.
fn tapped<T: serde::Serialize>(
    tap: &mut Option<&mut (dyn RecordTap + 'static)>,
    i: usize,
    log_ns: u64,
    v: &T,
) {
    if let (Some(t), Ok(payload)) = (tap.as_mut(), to_cdr_payload(v)) {
        t.message(i, log_ns, payload);
    }
}

fn send_all(
    reader: &BagReader,
    input: &Path,
    opts: &PlayOptions,
    pubs: &BTreeMap<String, (Pub, usize)>,
    ends: Ends<'_>,
    stop: &AtomicBool,
) -> Result<PlaySummary> {
    let Ends { clock, mut tap } = ends;
    let (start, wall0) = (Instant::now(), wall_ns());
    let mut t0: Option<u64> = None;
    let mut last_log = 0u64;
    let mut last_clock = Instant::now() - Duration::from_secs(1);
    let mut summary = PlaySummary {
        published: BTreeMap::new(),
        recorded_s: 0.0,
        unheard: Vec::new(),
    };
    let recorded_now = |t0: u64| t0 + (start.elapsed().as_secs_f64() * opts.rate * 1e9) as u64;
    let send_clock = |t: u64| {
        if let Some(c) = clock {
            let _ = c.publish(Clock {
                clock: Time::from_nanos(t as i64),
            });
        }
    };
    // Sleeps until recorded time `until`, publishing /clock every 10 ms of wall time.
    let wait_until = |t0: u64, until: u64, last_clock: &mut Instant| loop {
        if stop.load(Ordering::Relaxed) {
            return;
        }
        let now = recorded_now(t0);
        if now >= until {
            return;
        }
        if last_clock.elapsed() >= Duration::from_millis(10) {
            send_clock(now);
            *last_clock = Instant::now();
        }
        let left = Duration::from_secs_f64((until - now) as f64 * 1e-9 / opts.rate);
        std::thread::sleep(left.min(Duration::from_millis(10)));
    };
    for m in reader.messages() {
        let m = m?;
        let Some((p, index)) = pubs.get(&m.topic.topic) else {
            continue;
        };
        let t0 = *t0.get_or_insert(m.log_time);
        wait_until(t0, m.log_time, &mut last_clock);
        if stop.load(Ordering::Relaxed) {
            break;
        }
        send_clock(m.log_time);
        // Without /clock: the stamps move onto the wall clock, all by the same mapping.
        let restamp = (clock.is_none()).then_some(Restamp {
            log0: t0,
            wall0,
            rate: opts.rate,
        });
        let stamp = |t: Time| restamp.map_or(t, |r| r.apply(t));
        let log_ns = stamp(Time::from_nanos(m.log_time as i64)).as_nanos().max(0) as u64;
        let bad = |e: crate::messages::RosError| {
            RecordingError::new(input, None, format!("topic {}: {e}", m.topic.topic))
        };
        let ok = match p {
            Pub::Shaft(p) => {
                let mut v: ShaftState = from_cdr_payload(&m.data).map_err(bad)?;
                v.header.stamp = stamp(v.header.stamp);
                tapped(&mut tap, *index, log_ns, &v);
                p.publish(v).is_ok()
            }
            Pub::Joint(p) => {
                let mut v: JointState = from_cdr_payload(&m.data).map_err(bad)?;
                v.header.stamp = stamp(v.header.stamp);
                tapped(&mut tap, *index, log_ns, &v);
                p.publish(v).is_ok()
            }
            Pub::Profile(p) => {
                let mut v: SurfaceProfile = from_cdr_payload(&m.data).map_err(bad)?;
                v.header.stamp = stamp(v.header.stamp);
                tapped(&mut tap, *index, log_ns, &v);
                p.publish(v).is_ok()
            }
        };
        if ok {
            *summary.published.entry(m.topic.topic.clone()).or_insert(0) += 1;
        }
        last_log = m.log_time;
    }
    if let Some(t0) = t0 {
        summary.recorded_s = last_log.saturating_sub(t0) as f64 * 1e-9;
        if clock.is_some() {
            wait_until(t0, last_log + 1_000_000_000, &mut last_clock);
            send_clock(last_log + 1_000_000_000);
        }
    }
    Ok(summary)
}

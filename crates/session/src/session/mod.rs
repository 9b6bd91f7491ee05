//! The virtual sensor's session: received input messages in, output messages
//! out, with no clock and no I/O. The live node, offline replay and the demo
//! all run a [`Session`], which is what makes a replay of a live recording
//! reproduce its outputs exactly.
//!
//! Scheduling rule (the whole determinism argument):
//! - every input carries the node-clock time it was received at
//!   (`receive_ns`: wall-clock or `/clock` nanoseconds);
//! - blocks of `node.block_duration_ms` follow each other from the stamp of the
//!   first accepted drive input; block *k* is computed once the caller's clock
//!   has passed its end `E_k`, and before it the session applies exactly the
//!   queued inputs with `receive_ns ≤ E_k`, in receive order;
//! - so the outputs depend only on the sequence of (receive time, message)
//!   pairs, which a recording keeps as (log time, payload). A caller must offer
//!   every input received up to `now` before calling [`Session::advance_to`]`(now)`.
//!
//! With `compare.measured_topic` the measured accelerometer messages are inputs
//! too ([`Input::Measured`], applied by the same rule) and each HarmonicSpl is
//! followed by a [`Output::Comparison`] ([`compare`]).

pub mod compare;
pub mod parameter_events;
pub mod record;
pub mod recorded_params;
mod rejection;
pub mod replay;
pub mod replayed;
pub mod topics;

use std::collections::{BTreeMap, VecDeque};

use self::compare::{CompareConfig, Measured, MeasuredStats, SessionComparison};
pub use self::rejection::{InputRejection, Rejected};
use crate::config::{choice, ParamSet, Params};
use crate::error::{Error, Result};
use crate::messages::{
    from_cdr_payload, HarmonicComparison, HarmonicSpl, JointState, ParameterEvent, RosMessage,
    ShaftState, SurfaceProfile, Time, VibrationBlock,
};
use crate::pipeline::convert::{harmonic_spl, surface_from_profile, vibration_block};
use crate::pipeline::{
    BlockOutcome, DriveSample, InputLimits, Interpolation, Pipeline, PipelineSettings,
};
use crate::snippet::{snippet, MAX_NAME_BYTES, MAX_QUOTE_BYTES};

/// Settings of a session, from the `node.*` parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionSettings {
    /// The block loop.
    pub pipeline: PipelineSettings,
    /// Model time between two `HarmonicSpl` outputs, s.
    pub harmonics_period_s: f64,
    /// Inputs stamped further than this from their receive time are rejected, s.
    pub max_stamp_skew_s: f64,
    /// The `JointState` joint that is the pinion shaft.
    pub joint_name: String,
}

impl SessionSettings {
    /// The settings the `node.*` parameters (and `analysis.harmonics`,
    /// `analysis.steps_per_cycle`, `analysis.max_step_us`) describe.
    pub fn from_params(p: &Params) -> gearnoise_core::Result<Self> {
        let node = &p.node;
        let rate = node.sample_rate_hz;
        let block_s = node.block_duration_ms * 1e-3;
        let samples = (block_s * rate).round();
        if samples < 1.0 {
            return Err(Error::invalid(
                "node.block_duration_ms",
                node.block_duration_ms,
                format!(
                    "at least one sample period ({:.4} ms) at node.sample_rate_hz",
                    1e3 / rate
                ),
            ));
        }
        let (min_torque, max_torque) = (node.min_torque_nm, node.max_torque_nm);
        if min_torque > max_torque {
            return Err(Error::invalid(
                "node.min_torque_nm",
                crate::error::compact(min_torque),
                format!("≤ node.max_torque_nm = {max_torque}"),
            ));
        }
        Ok(SessionSettings {
            pipeline: PipelineSettings {
                block_samples: samples as usize,
                sample_rate_hz: rate,
                steps_per_cycle: p.analysis.steps_per_cycle as usize,
                max_step_seconds: p.analysis.max_step_us * 1e-6,
                integrator: p.analysis.integrator,
                revolutions: node.order_revolutions as usize,
                harmonics: p.analysis.harmonics as usize,
                input_timeout_s: node.input_timeout_s,
                interpolation: match node.interpolation {
                    choice::Interpolation::Linear => Interpolation::Linear,
                    choice::Interpolation::Hold => Interpolation::Hold,
                },
                limits: InputLimits {
                    max_speed_rpm: node.max_speed_rpm,
                    min_torque_nm: min_torque,
                    max_torque_nm: max_torque,
                    max_reorder_s: 0.0,
                },
            },
            harmonics_period_s: 1.0 / node.harmonics_rate_hz,
            max_stamp_skew_s: node.max_stamp_skew_s,
            joint_name: node.joint_name.clone(),
        })
    }
}

/// One input message.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// Pinion speed and torque.
    Shaft(ShaftState),
    /// Joint states, of which the `node.joint_name` joint is the pinion shaft.
    Joint(JointState),
    /// A new tooth surface of one gear.
    Profile(SurfaceProfile),
    /// Parameter changes (the live input limits) of the session's node.
    Parameters(ParameterEvent),
    /// A message of the live comparison's measured stream (`compare.measured_topic`).
    Measured(Measured),
}

/// The message types the session takes as inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    Shaft,
    Joint,
    Profile,
    Parameters,
}

impl InputKind {
    /// The input kind of ROS type `pkg/msg/Type` (or `pkg/Type`); None for
    /// types that are not inputs of the node.
    pub fn of_type(type_name: &str) -> Option<Self> {
        let norm = type_name.replace("/msg/", "/");
        [
            (ShaftState::TYPE, InputKind::Shaft),
            (JointState::TYPE, InputKind::Joint),
            (SurfaceProfile::TYPE, InputKind::Profile),
            (ParameterEvent::TYPE, InputKind::Parameters),
        ]
        .into_iter()
        .find(|(t, _)| t.short_name() == norm)
        .map(|(_, k)| k)
    }

    /// The input in a CDR payload of this kind.
    pub fn decode(self, payload: &[u8]) -> crate::messages::RosResult<Input> {
        Ok(match self {
            InputKind::Shaft => Input::Shaft(from_cdr_payload(payload)?),
            InputKind::Joint => Input::Joint(from_cdr_payload(payload)?),
            InputKind::Profile => Input::Profile(from_cdr_payload(payload)?),
            InputKind::Parameters => Input::Parameters(from_cdr_payload(payload)?),
        })
    }
}

impl Input {
    /// Short name of the input, as used in rejection counters.
    pub fn kind(&self) -> &'static str {
        match self {
            Input::Shaft(_) => "shaft_state",
            Input::Joint(_) => "joint_states",
            Input::Profile(_) => "surface_profile",
            Input::Parameters(_) => "parameter_events",
            Input::Measured(_) => "measured",
        }
    }

    /// The stamp of the message's header (a headerless measured message: 0).
    pub fn stamp(&self) -> Time {
        match self {
            Input::Shaft(m) => m.header.stamp,
            Input::Joint(m) => m.header.stamp,
            Input::Profile(m) => m.header.stamp,
            Input::Parameters(m) => m.stamp,
            Input::Measured(m) => m.stamp.unwrap_or_default(),
        }
    }
}

/// An input message with the node-clock time it was received at.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Node clock at reception, ns (wall clock since the Unix epoch, or `/clock`).
    pub receive_ns: u64,
    pub input: Input,
}

/// One output message.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    Vibration(VibrationBlock),
    Harmonics(HarmonicSpl),
    /// The live comparison, right after the HarmonicSpl it goes with (same header).
    Comparison(HarmonicComparison),
}

/// An output with the node-clock instant it became due (the end of its block), ns.
#[derive(Debug, Clone, PartialEq)]
pub struct Emitted {
    pub at_ns: u64,
    pub output: Output,
}

/// Counters and state for `/diagnostics`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Health {
    /// No fresh speed input: outputs have stopped (or never started).
    pub stale: bool,
    /// Age of the newest accepted drive input at the last block start, s (∞ without any).
    pub input_age_s: f64,
    /// Blocks computed.
    pub blocks: u64,
    /// Blocks skipped for stale input.
    pub stale_blocks: u64,
    /// Rejected inputs per `kind.field`.
    pub rejected: BTreeMap<String, u64>,
    /// Model time of the next block start, ns (None before the first input).
    pub model_time_ns: Option<u64>,
    /// The measured stream's counters (None without a live comparison).
    pub measured: Option<MeasuredStats>,
}

/// The session: a pipeline, its queue of received inputs and the output schedule.
#[derive(Debug, Clone)]
pub struct Session {
    params: ParamSet,
    settings: SessionSettings,
    pipeline: Pipeline,
    queue: VecDeque<Received>,
    /// Model time origin, ns: the first accepted drive stamp, floored to a second.
    /// Model times inside the pipeline are seconds since it (for precision).
    epoch_ns: Option<u64>,
    next_report_ns: u64,
    rejections: Vec<Rejected>,
    health: Health,
    /// The node whose parameter events apply (fully qualified; None: none do).
    node_name: Option<String>,
    /// The live comparison (with `compare.measured_topic`).
    compare: Option<SessionComparison>,
}

/// ns → s since `epoch`.
fn rel_s(ns: u64, epoch: u64) -> f64 {
    (ns as i128 - epoch as i128) as f64 * 1e-9
}

/// s since `epoch` → ns (saturating at 0 and at `u64::MAX`).
fn abs_ns(s: f64, epoch: u64) -> u64 {
    u64::try_from((epoch as i128 + (s * 1e9).round() as i128).max(0)).unwrap_or(u64::MAX)
}

impl Session {
    /// A session for the system, acoustics and node settings of `params`.
    pub fn new(params: &ParamSet) -> Result<Self> {
        let typed = params.typed();
        let settings = SessionSettings::from_params(&typed)?;
        let pipeline = Pipeline::new(&typed, settings.pipeline.clone())?;
        let compare =
            CompareConfig::from_params(&typed)?.map(|c| SessionComparison::new(c, &typed));
        Ok(Session {
            params: params.clone(),
            settings,
            pipeline,
            queue: VecDeque::new(),
            epoch_ns: None,
            next_report_ns: 0,
            rejections: Vec::new(),
            health: Health {
                stale: true,
                input_age_s: f64::INFINITY,
                ..Health::default()
            },
            node_name: None,
            compare,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &SessionSettings {
        &self.settings
    }

    /// Replace the accepted input ranges (the live `node.max_speed_rpm`,
    /// `node.min_torque_nm`, `node.max_torque_nm` parameters); takes effect for the next
    /// input applied.
    pub fn set_input_limits(&mut self, limits: InputLimits) {
        self.settings.pipeline.limits = limits;
        self.pipeline.set_limits(limits);
    }

    /// Queue a received input; it is validated and applied when its turn comes.
    pub fn receive(&mut self, r: Received) {
        self.queue.push_back(r);
    }

    /// Whether the block grid has started (at the first accepted drive input).
    fn started(&self) -> bool {
        self.pipeline.clock().started()
    }

    /// End of the next block, node-clock ns (None before the first accepted drive input).
    pub fn next_due_ns(&self) -> Option<u64> {
        let epoch = self.epoch_ns.filter(|_| self.started())?;
        self.grid_ns(1, epoch)
    }

    /// Compute every block whose end is ≤ `now_ns`, passing each output to `sink`
    /// in order. Every input received up to `now_ns` must have been offered.
    pub fn advance_to(&mut self, now_ns: u64, mut sink: impl FnMut(Emitted)) {
        // Before the first accepted drive input there is no block grid: inputs
        // are applied one by one until one starts it.
        while !self.started() {
            let Some(r) = self.queue.pop_front() else {
                return;
            };
            self.apply(r);
        }
        while let Some(end_ns) = self.next_due_ns().filter(|&e| e <= now_ns) {
            while self.queue.front().is_some_and(|r| r.receive_ns <= end_ns) {
                let r = self.queue.pop_front().expect("front exists");
                self.apply(r);
            }
            if self.pipeline.stale_until_new_input() {
                // Every block ending before the next input is stale: skip
                // them at once (a gap of hours in a recording costs nothing).
                let limit = match self.queue.front() {
                    Some(r) => now_ns.min(r.receive_ns - 1),
                    None => now_ns,
                };
                self.skip_stale(limit);
            } else {
                self.step(end_ns, &mut sink);
            }
        }
    }

    /// The j-th block boundary from now, node-clock ns (0: the next block's start,
    /// j ≥ 1: the end of the j-th block from now): the pipeline's block grid
    /// ([`crate::pipeline::BlockClock`]) from the epoch, in integers (None past the
    /// end of the u64 clock, year 2554: a block ending there never comes due, so
    /// a bag logged up to `u64::MAX` ns cannot make the block loop run forever).
    fn grid_ns(&self, j: u64, epoch: u64) -> Option<u64> {
        let rel = self.pipeline.clock().boundary_ns(j)?;
        u64::try_from((epoch as i128 + rel as i128).max(0)).ok()
    }

    /// Every (stale) block ending at or before `limit_ns`, the next one's end
    /// being at or before it, as [`Self::step`] would run them one by one.
    fn skip_stale(&mut self, limit_ns: u64) {
        let epoch = self.epoch_ns.expect("started sessions have an epoch");
        // The last block ending by the limit: double, then bisect.
        const MAX_BLOCKS: u64 = 1 << 62;
        let mut hi = 1;
        let ends_by = |j| self.grid_ns(j, epoch).is_some_and(|e| e <= limit_ns);
        while hi < MAX_BLOCKS && ends_by(2 * hi) {
            hi *= 2;
        }
        let (mut lo, mut hi) = (hi, (2 * hi).min(MAX_BLOCKS));
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if ends_by(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let last_end = self.grid_ns(lo, epoch).unwrap_or(limit_ns);
        self.health.stale_blocks += lo;
        self.health.stale = true;
        self.health.input_age_s = self.pipeline.skip_stale_blocks(lo);
        // A stale block reports no harmonics but moves the report schedule on.
        self.report_due(last_end);
    }

    /// Rejections since the last call.
    pub fn take_rejections(&mut self) -> Vec<Rejected> {
        std::mem::take(&mut self.rejections)
    }

    /// Counters and state.
    /// Propagators and stage grids the model built so far.
    pub fn propagator_builds(&self) -> crate::dynamics::simulator::BuildCounts {
        self.pipeline.propagator_builds()
    }

    /// Time the propagator builds with a benchmark's `clock` (see
    /// [`Pipeline::time_builds_with`]).
    pub fn time_builds_with(&mut self, clock: crate::dynamics::simulator::BuildClock) {
        self.pipeline.time_builds_with(clock);
    }

    pub fn health(&self) -> Health {
        let mut h = self.health.clone();
        h.model_time_ns = self
            .epoch_ns
            .filter(|_| self.started())
            .and_then(|e| self.grid_ns(0, e));
        h.measured = self.compare.as_ref().map(|c| c.stats().clone());
        h
    }

    fn step(&mut self, end_ns: u64, sink: &mut impl FnMut(Emitted)) {
        let epoch = self.epoch_ns.expect("started sessions have an epoch");
        let start_ns = self.grid_ns(0, epoch).unwrap_or(u64::MAX);
        match self.pipeline.step_block() {
            BlockOutcome::Block(b) => {
                if let Some(c) = self.compare.as_mut() {
                    c.predicted(&b);
                }
                self.health.blocks += 1;
                self.health.stale = false;
                self.health.input_age_s =
                    self.input_age(rel_s(end_ns, epoch) - self.pipeline.block_seconds());
                let mut msg = vibration_block(&b);
                msg.header.stamp = Time::from_nanos(start_ns as i64);
                sink(Emitted {
                    at_ns: end_ns,
                    output: Output::Vibration(msg),
                });
            }
            BlockOutcome::Stale { input_age_s } => {
                self.health.stale_blocks += 1;
                self.health.stale = true;
                self.health.input_age_s = input_age_s;
            }
        }
        if self.report_due(end_ns) {
            if let Some(r) = self.pipeline.harmonics() {
                let mut msg = harmonic_spl(&r);
                msg.header.stamp = Time::from_nanos(abs_ns(r.time, epoch) as i64);
                let compared = self
                    .compare
                    .as_mut()
                    .and_then(|c| c.comparison(&msg.header));
                sink(Emitted {
                    at_ns: end_ns,
                    output: Output::Harmonics(msg),
                });
                if let Some(c) = compared {
                    sink(Emitted {
                        at_ns: end_ns,
                        output: Output::Comparison(c),
                    });
                }
            }
        }
    }

    /// Whether a harmonic report is due at a block ending at `end_ns`; if so,
    /// the schedule moves on to the first report time after it.
    fn report_due(&mut self, end_ns: u64) -> bool {
        if end_ns < self.next_report_ns {
            return false;
        }
        let period = self.harmonics_period_ns();
        self.next_report_ns += ((end_ns - self.next_report_ns) / period + 1) * period;
        true
    }

    /// Model time between two harmonic reports, ns (at least 1).
    fn harmonics_period_ns(&self) -> u64 {
        ((self.settings.harmonics_period_s * 1e9).round() as u64).max(1)
    }

    fn input_age(&self, t: f64) -> f64 {
        self.pipeline
            .latest_drive()
            .map_or(f64::INFINITY, |s| (t - s.time).max(0.0))
    }

    /// Validate and apply one input.
    fn apply(&mut self, r: Received) {
        let kind = r.input.kind();
        if let Err(InputRejection { field, reason }) = self.try_apply(&r) {
            *self
                .health
                .rejected
                .entry(format!("{kind}.{}", snippet(&field, MAX_NAME_BYTES)))
                .or_insert(0) += 1;
            // The reason may quote the offending value, of any length: bounded here, so
            // /diagnostics, /rosout and the recording quote at most a snippet of it.
            self.rejections.push(Rejected {
                receive_ns: r.receive_ns,
                topic_kind: kind,
                field: snippet(&field, MAX_NAME_BYTES),
                reason: snippet(&reason, MAX_QUOTE_BYTES),
            });
        }
    }

    fn try_apply(&mut self, r: &Received) -> std::result::Result<(), InputRejection> {
        if let Input::Measured(m) = &r.input {
            // Judged (and counted) by the comparison; without one, not an input.
            let epoch = self.epoch_ns.filter(|_| self.started());
            if let Some(c) = self.compare.as_mut() {
                c.measured(m, r.receive_ns, epoch);
            }
            return Ok(());
        }
        let stamp = r.input.stamp().as_nanos();
        let skew = (stamp as i128 - r.receive_ns as i128) as f64 * 1e-9;
        // A profile's stamp says from when it applies: a transient-local late joiner gets
        // it long after that, so only profiles stamped in the future are skewed.
        let late_ok = matches!(r.input, Input::Profile(_)) && skew < 0.0;
        if stamp < 0 || (skew.abs() > self.settings.max_stamp_skew_s && !late_ok) {
            return Err(InputRejection::new(
                "header.stamp",
                format!(
                    "stamp {:.6} s is {skew:+.3} s from the receive time {:.6} s: accepted within \
                     ±{} s (node.max_stamp_skew_s)",
                    stamp as f64 * 1e-9,
                    r.receive_ns as f64 * 1e-9,
                    self.settings.max_stamp_skew_s
                ),
            ));
        }
        let stamp = stamp as u64;
        let (speed_rpm, torque_nm, names) = match &r.input {
            Input::Profile(p) => {
                let surface = surface_from_profile(&self.params, p)
                    .map_err(|e| InputRejection::of(&e, "profile"))?;
                self.pipeline.set_surface(surface);
                return Ok(());
            }
            Input::Parameters(event) => return self.apply_parameter_event(event),
            Input::Measured(_) => return Ok(()),
            Input::Shaft(m) => (m.speed_rpm, m.torque_nm, ("speed_rpm", "torque_nm")),
            Input::Joint(m) => {
                let Some(i) = m.name.iter().position(|n| *n == self.settings.joint_name) else {
                    // Other joints' states: not ours, not an error.
                    return Ok(());
                };
                let pick = |v: &[f64], field: &str| {
                    v.get(i).copied().ok_or_else(|| {
                        InputRejection::new(
                            field,
                            format!(
                                "{field} has {} entries, joint `{}` is entry {i}: accepted one entry per name",
                                v.len(),
                                self.settings.joint_name
                            ),
                        )
                    })
                };
                let omega = pick(&m.velocity, "velocity")?;
                let effort = pick(&m.effort, "effort")?;
                (
                    omega * 60.0 / (2.0 * std::f64::consts::PI),
                    effort,
                    ("velocity", "effort"),
                )
            }
        };
        let epoch = *self.epoch_ns.get_or_insert(stamp - stamp % 1_000_000_000);
        let sample = DriveSample {
            time: rel_s(stamp, epoch),
            speed_rpm,
            torque_nm,
        };
        let was_started = self.started();
        match self.pipeline.push_drive(sample) {
            Ok(()) => {
                if !was_started {
                    self.next_report_ns = stamp + self.harmonics_period_ns();
                }
                Ok(())
            }
            Err(e) => {
                let field = match e.field() {
                    "speed_rpm" => names.0,
                    "torque_nm" => names.1,
                    _ => "header.stamp",
                };
                Err(InputRejection::new(field, e.to_string()))
            }
        }
    }
}

//! `gearnoise demo`: the node's session driven in-process by a simulated rig,
//! optionally recorded to a bag exactly as the node would record it.

pub mod rig;

use crate::config::ParamSet;
use crate::error::Result;
use crate::messages::{HarmonicSpl, Time};
use crate::pipeline::convert::shaft_state;
use crate::session::record::SessionRecorder;
use crate::session::replay::feed;
use crate::session::{Emitted, Input, Output, Received, Session};
pub use rig::RunUp;

/// Node-clock time of the rig's t = 0, ns: 2026-01-01T00:00:00Z. Fixed, so
/// that a demo recording is the same bits on every run and machine.
pub const DEMO_EPOCH_NS: u64 = 1_767_225_600_000_000_000;

/// What the demo run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoRun {
    /// Harmonic reports as published, with the torque step index.
    pub reports: Vec<(usize, HarmonicSpl)>,
    /// Number of vibration blocks computed.
    pub blocks: usize,
    /// Simulated seconds.
    pub seconds: f64,
}

/// The rig's input messages in receive order: `ShaftState` at the rig's rate
/// (received the instant they are stamped) and the profile change.
pub fn rig_inputs(rig: &RunUp) -> Vec<Received> {
    let ns = |t: f64| DEMO_EPOCH_NS + (t * 1e9).round() as u64;
    let mut inputs: Vec<Received> = rig
        .samples()
        .iter()
        .map(|s| {
            let mut msg = shaft_state(s);
            msg.header.stamp = Time::from_nanos(ns(s.time) as i64);
            Received {
                receive_ns: ns(s.time),
                input: Input::Shaft(msg),
            }
        })
        .collect();
    let at = ns(rig.profile_change_s);
    let profile = Received {
        receive_ns: at,
        input: Input::Profile(rig.changed_profile(Time::from_nanos(at as i64))),
    };
    let i = inputs.partition_point(|r| r.receive_ns <= at);
    inputs.insert(i, profile);
    inputs
}

/// Run the rig through a session. `recorder` (if any) gets every input and
/// output; `on_output` sees every output (e.g. to publish it).
pub fn run_demo(
    params: &ParamSet,
    rig: &RunUp,
    recorder: Option<&mut SessionRecorder>,
    on_output: impl FnMut(&Emitted),
) -> Result<DemoRun> {
    run_demo_until(params, rig, recorder, || false, on_output)
}

/// [`run_demo`] that stops offering the rig's inputs once `stop()` says so
/// (a signal): the run then ends at the last input offered, and the caller
/// can finish its bag.
pub fn run_demo_until(
    params: &ParamSet,
    rig: &RunUp,
    recorder: Option<&mut SessionRecorder>,
    stop: impl Fn() -> bool,
    mut on_output: impl FnMut(&Emitted),
) -> Result<DemoRun> {
    let mut session = Session::new(params)?;
    let mut out = DemoRun {
        reports: Vec::new(),
        blocks: 0,
        seconds: rig.duration_s,
    };
    let inputs = rig_inputs(rig).into_iter().take_while(|_| !stop()).map(Ok);
    feed(&mut session, inputs, recorder, 0, |e| {
        match &e.output {
            Output::Vibration(_) => out.blocks += 1,
            Output::Harmonics(h) => {
                let t =
                    (h.header.stamp.as_nanos() as u64).saturating_sub(DEMO_EPOCH_NS) as f64 * 1e-9;
                out.reports.push((rig.step_at(t), h.clone()));
            }
            // The demo feeds no measured stream.
            Output::Comparison(_) => {}
        }
        on_output(e);
    })?;
    Ok(out)
}

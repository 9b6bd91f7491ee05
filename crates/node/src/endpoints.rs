//! The node's DDS endpoints: its readers (registered with the loop's poll) and writers,
//! with the QoS of the topic table (`session::topics`), and the draining of a reader.

use ros2_client::dds::rustdds::mio1::event::Source;
use ros2_client::dds::rustdds::mio1::{Interest, Poll, Token};
use ros2_client::{Node, Publisher, Subscription};

use super::measured::MeasuredSubscription;
use super::topics::{advertise, subscribe};
use crate::diagnostics::LoopStats;
use crate::error::{NodeError, Result};
use crate::messages::{
    Clock, DiagnosticArray, HarmonicComparison, HarmonicSpl, JointState, ShaftState,
    SurfaceProfile, VibrationBlock,
};
use crate::session::compare::CompareConfig;
use crate::session::topics::{self as table, TopicNames};
use crate::session::{Emitted, Output};

/// Takes every message there is (readiness is edge-triggered); counts in `stats` those
/// that could not be decoded (at most 10,000 per call, so a flood cannot hold the loop).
pub(crate) fn drain<M: serde::de::DeserializeOwned + 'static>(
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

/// The node's readers: the inputs, `/clock` in sim time, the measured topic with a live
/// comparison.
pub(crate) struct Readers {
    pub(crate) shaft: Subscription<ShaftState>,
    pub(crate) joint: Subscription<JointState>,
    pub(crate) profile: Subscription<SurfaceProfile>,
    pub(crate) clock: Option<Subscription<Clock>>,
    pub(crate) measured: Option<MeasuredSubscription>,
}

impl Readers {
    /// Subscribes on `node` to the topics of `names` (`/clock` if `sim_time`) and to the
    /// measured topic of `measured` (its configuration and remapped name).
    pub(crate) fn subscribe(
        node: &mut Node,
        names: &TopicNames,
        sim_time: bool,
        measured: Option<(&CompareConfig, &str)>,
    ) -> Result<Self> {
        Ok(Readers {
            shaft: subscribe(node, &names.shaft_state, &table::SHAFT_STATE)?,
            joint: subscribe(node, &names.joint_states, &table::JOINT_STATES)?,
            profile: subscribe(node, &names.surface_profile, &table::SURFACE_PROFILE)?,
            clock: match sim_time {
                true => Some(subscribe(node, &names.clock, &table::CLOCK)?),
                false => None,
            },
            measured: match measured {
                Some((c, topic)) => Some(MeasuredSubscription::new(node, topic, c)?),
                None => None,
            },
        })
    }

    /// Registers every reader with `poll`, so that a message wakes the loop.
    pub(crate) fn register(&mut self, poll: &Poll) -> Result<()> {
        let reg = |s: &mut dyn Source, t: usize| {
            poll.registry()
                .register(s, Token(t), Interest::READABLE)
                .map_err(|e| NodeError::dds("registering a reader", e))
        };
        reg(&mut self.shaft, 0)?;
        reg(&mut self.joint, 1)?;
        reg(&mut self.profile, 2)?;
        if let Some(c) = self.clock.as_mut() {
            reg(c, 3)?;
        }
        if let Some(m) = self.measured.as_mut() {
            reg(m.source(), 4)?;
        }
        Ok(())
    }
}

/// The node's writers: the outputs, the diagnostics, the comparison with a live
/// comparison.
pub(crate) struct Writers {
    vibration: Publisher<VibrationBlock>,
    harmonics: Publisher<HarmonicSpl>,
    pub(crate) diagnostics: Publisher<DiagnosticArray>,
    comparison: Option<Publisher<HarmonicComparison>>,
}

impl Writers {
    /// Publishers on `node` of the topics of `names` (the comparison if `comparing`).
    pub(crate) fn create(node: &mut Node, names: &TopicNames, comparing: bool) -> Result<Self> {
        Ok(Writers {
            vibration: advertise(node, &names.vibration, &table::VIBRATION)?,
            harmonics: advertise(node, &names.harmonics, &table::HARMONICS)?,
            diagnostics: advertise(node, &names.diagnostics, &table::DIAGNOSTICS)?,
            comparison: match comparing {
                true => Some(advertise(node, &names.comparison, &table::COMPARISON)?),
                false => None,
            },
        })
    }

    /// Publishes one output of the session; whether the writer took it.
    pub(crate) fn publish(&self, e: &Emitted) -> bool {
        match &e.output {
            Output::Vibration(m) => self.vibration.publish(m.clone()).is_ok(),
            Output::Harmonics(m) => self.harmonics.publish(m.clone()).is_ok(),
            Output::Comparison(m) => self
                .comparison
                .as_ref()
                .is_some_and(|p| p.publish(m.clone()).is_ok()),
        }
    }
}

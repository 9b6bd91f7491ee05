//! Live comparison for the node: fed the measured samples as they arrive and
//! the predicted vibration blocks, it order-tracks both over the same number
//! of whole revolutions, each sample placed on the mesh phase the prediction
//! carries (the block's `mesh_phase` advanced at its speed), and yields a
//! [`HarmonicComparison`]. Pure: no clock, no DDS; the session
//! ([`crate::session`]) feeds it, live and in replay alike.

use std::collections::VecDeque;

use super::report::rms_level_db;
use crate::messages::types::{HarmonicComparison, Header, Time};
use crate::pipeline::{OrderTracker, PhaseSample, VibrationData};

/// One predicted block's phase reference.
#[derive(Debug, Clone, Copy)]
struct PhaseRef {
    start_s: f64,
    end_s: f64,
    phase: f64,
    /// Mesh cycles per second.
    rate: f64,
    speed_rpm: f64,
    torque_nm: f64,
}

/// Live measured-vs-predicted order tracking; see the [module docs](self).
#[derive(Debug, Clone)]
pub struct LiveComparison {
    teeth: u32,
    revolutions: usize,
    harmonics: usize,
    /// Which predicted acceleration: 0 = px, 1 = py, 2 = gx, 3 = gy.
    channel: usize,
    delay_s: f64,
    refs: VecDeque<PhaseRef>,
    pending: VecDeque<(f64, f64)>,
    measured: OrderTracker<1>,
    predicted: OrderTracker<1>,
    frame_id: String,
    /// Most measured samples kept waiting for the prediction (oldest dropped).
    max_pending: usize,
}

impl LiveComparison {
    /// A comparison of channel `channel` (0 = a_px … 3 = a_gy) of the
    /// prediction over windows of `revolutions` revolutions of a
    /// `teeth`-tooth pinion at mesh harmonics 1..=`harmonics`; the measured
    /// stream is taken `delay_s` s late (its stamps are moved back by it).
    pub fn new(
        teeth: u32,
        revolutions: usize,
        harmonics: usize,
        channel: usize,
        delay_s: f64,
    ) -> Self {
        LiveComparison {
            teeth,
            revolutions,
            harmonics,
            channel: channel.min(3),
            delay_s,
            refs: VecDeque::new(),
            pending: VecDeque::new(),
            measured: OrderTracker::new(revolutions, teeth, harmonics),
            predicted: OrderTracker::new(revolutions, teeth, harmonics),
            frame_id: String::new(),
            max_pending: usize::MAX,
        }
    }

    /// Keeps at most `max` measured samples waiting for a predicted block to cover
    /// them (the oldest are dropped), so that a prediction that stopped cannot make
    /// them pile up.
    pub fn with_pending_limit(mut self, max: usize) -> Self {
        self.max_pending = max.max(1);
        self
    }

    /// Sets the `frame_id` of the messages yielded.
    pub fn with_frame_id(mut self, frame_id: impl Into<String>) -> Self {
        self.frame_id = frame_id.into();
        self
    }

    /// Feeds one predicted block.
    pub fn push_predicted(&mut self, block: &VibrationData) {
        let rate = f64::from(self.teeth) * block.speed_rpm / 60.0;
        let samples = &block.accel[self.channel];
        let dt = 1.0 / block.sample_rate_hz;
        for (k, &v) in samples.iter().enumerate() {
            self.predicted.push(PhaseSample {
                phase: block.mesh_phase + rate * k as f64 * dt,
                time: block.start_time + k as f64 * dt,
                values: [v],
            });
        }
        self.refs.push_back(PhaseRef {
            start_s: block.start_time,
            end_s: block.start_time + samples.len() as f64 * dt,
            phase: block.mesh_phase,
            rate,
            speed_rpm: block.speed_rpm,
            torque_nm: block.torque_nm,
        });
        // Keep about two windows of phase references.
        let keep = 2.0 * (self.revolutions * self.teeth as usize) as f64;
        while self.refs.len() > 2
            && self.refs.back().map_or(0.0, |b| b.phase) - self.refs[1].phase > keep
        {
            self.refs.pop_front();
        }
        self.drain_pending();
    }

    /// Feeds measured samples: the first at `t0` (s, the stream's clock),
    /// spaced by 1/`fs`, in m/s².
    pub fn push_measured(&mut self, t0: f64, fs: f64, samples: &[f64]) {
        for (k, &v) in samples.iter().enumerate() {
            self.pending
                .push_back((t0 + k as f64 / fs - self.delay_s, v));
        }
        self.drain_pending();
        let excess = self.pending.len().saturating_sub(self.max_pending);
        self.pending.drain(..excess);
    }

    fn drain_pending(&mut self) {
        while let Some(&(t, v)) = self.pending.front() {
            let Some(last) = self.refs.back() else { return };
            if t >= last.end_s {
                return;
            }
            self.pending.pop_front();
            // Only samples inside a predicted block: none across a gap of the prediction.
            let covering = self.refs.iter().rev().find(|r| r.start_s <= t);
            if let Some(r) = covering.filter(|r| t < r.end_s) {
                self.measured.push(PhaseSample {
                    phase: r.phase + (t - r.start_s) * r.rate,
                    time: t,
                    values: [v],
                });
            }
        }
    }

    /// The comparison over the last window, once both streams fill one.
    pub fn comparison(&self) -> Option<HarmonicComparison> {
        let m = self.measured.mesh_harmonics(self.harmonics)?;
        let p = self.predicted.mesh_harmonics(self.harmonics)?;
        let last = self.refs.back()?;
        let db = rms_level_db;
        let measured_db: Vec<f64> = m.iter().map(|c| db(c[0].norm())).collect();
        let predicted_db: Vec<f64> = p.iter().map(|c| db(c[0].norm())).collect();
        let difference_db: Vec<f64> = measured_db
            .iter()
            .zip(&predicted_db)
            .map(|(a, b)| a - b)
            .collect();
        // Means over the blocks of the last window.
        let cycles = (self.revolutions * self.teeth as usize) as f64;
        let window: Vec<&PhaseRef> = self
            .refs
            .iter()
            .filter(|r| r.phase >= last.phase - cycles)
            .collect();
        let mean = |f: fn(&PhaseRef) -> f64| {
            window.iter().map(|r| f(r)).sum::<f64>() / window.len().max(1) as f64
        };
        let rms = (difference_db.iter().map(|d| d * d).sum::<f64>()
            / difference_db.len().max(1) as f64)
            .sqrt();
        Some(HarmonicComparison {
            header: Header::new(Time::from_secs_f64(last.end_s), self.frame_id.clone()),
            speed_rpm: mean(|r| r.speed_rpm),
            torque_nm: mean(|r| r.torque_nm),
            mesh_frequency_hz: mean(|r| r.rate),
            revolutions: self.revolutions as u32,
            delay_s: self.delay_s,
            order: (1..=self.harmonics as u32).collect(),
            measured_db,
            predicted_db,
            difference_db,
            rms_difference_db: rms,
        })
    }
}

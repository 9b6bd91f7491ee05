//! What the probe receives: the node's outputs (one JSON line each), the
//! latency steps timed on the vibration blocks, and the `--echo` republishing.

use std::time::{Duration, Instant};

use ros2_client::{Node, Publisher, Subscription};
use serde_json::json;

use gearnoise_messages::{
    DiagnosticArray, Float64MultiArray, HarmonicComparison, HarmonicSpl, VibrationBlock,
};
use gearnoise_node::error::Result;
use gearnoise_node::topics::{publisher, subscribe, wall_ns};
use gearnoise_session::session::topics::{self as table, TopicNames};

use crate::line;

/// The latency benchmark: speed steps and the times to the blocks that show them.
pub(crate) struct Latency {
    /// Steps to make (0: no benchmark).
    steps: usize,
    /// Steps made.
    step: usize,
    /// The step in flight: (speed, wall ns sent; 0 until published).
    step_sent: Option<(f64, u64)>,
    /// When the next step may be made.
    next_step_at: Instant,
    /// The current step's time to the first block ending after its stamp, ms.
    first_use: Option<f64>,
    /// Per step: to the first block ending after its stamp (the first that
    /// uses it), ms.
    first_uses: Vec<f64>,
    /// Per step: to the first block starting at the new speed (an upper bound), ms.
    full_blocks: Vec<f64>,
}

impl Latency {
    pub(crate) fn new(steps: usize) -> Self {
        Latency {
            steps,
            step: 0,
            step_sent: None,
            next_step_at: Instant::now() + Duration::from_millis(300),
            first_use: None,
            first_uses: Vec::new(),
            full_blocks: Vec::new(),
        }
    }

    /// Whether the probe measures latency.
    pub(crate) fn active(&self) -> bool {
        self.steps > 0
    }

    /// Every step made and answered.
    pub(crate) fn done(&self) -> bool {
        self.step >= self.steps && self.step_sent.is_none()
    }

    /// The speed to publish: `base` plus the step count, starting the next
    /// step when it is due.
    pub(crate) fn speed(&mut self, base: f64) -> f64 {
        if self.step_sent.is_none() && Instant::now() >= self.next_step_at && self.step < self.steps
        {
            self.step += 1;
            self.step_sent = Some((base + self.step as f64, 0));
        }
        match self.step_sent {
            Some((s, _)) => s,
            None => base + self.step as f64,
        }
    }

    /// An input published (`ok`) at wall time `now_ns`: the time of an unsent step.
    pub(crate) fn sent(&mut self, ok: bool, now_ns: u64) {
        if let Some((s, 0)) = self.step_sent {
            if ok {
                self.step_sent = Some((s, now_ns));
            }
        }
    }

    /// A block ending at `end_ns` at `speed_rpm`, received at `recv_ns`.
    fn block(&mut self, end_ns: f64, speed_rpm: f64, recv_ns: u64) {
        if let Some((s, sent)) = self.step_sent {
            let ms = recv_ns.saturating_sub(sent) as f64 * 1e-6;
            if sent > 0 && end_ns > sent as f64 && self.first_use.is_none() {
                self.first_use = Some(ms);
            }
            if sent > 0 && speed_rpm == s {
                self.first_uses.extend(self.first_use.take());
                self.full_blocks.push(ms);
                self.step_sent = None;
                self.next_step_at = Instant::now() + Duration::from_millis(200);
            }
        }
    }

    /// One `latency_ms` line per measure: count, p50, p99, max.
    pub(crate) fn print(self) {
        for (what, mut v) in [
            ("first_use", self.first_uses),
            ("full_block", self.full_blocks),
        ] {
            v.sort_by(f64::total_cmp);
            let q = |p: f64| {
                v.get(((v.len() as f64 - 1.0) * p).round() as usize)
                    .copied()
            };
            line(json!({"kind": "latency_ms", "to": what, "count": v.len(),
                "p50": q(0.5), "p99": q(0.99), "max": v.last()}));
        }
    }
}

/// The node's outputs the probe listens to.
pub(crate) struct Outputs {
    vibration: Subscription<VibrationBlock>,
    harmonics: Subscription<HarmonicSpl>,
    diagnostics: Subscription<DiagnosticArray>,
    comparison: Subscription<HarmonicComparison>,
}

impl Outputs {
    pub(crate) fn subscribe(node: &mut Node, n: &TopicNames) -> Result<Self> {
        Ok(Outputs {
            vibration: subscribe(node, &n.vibration, &table::VIBRATION)?,
            harmonics: subscribe(node, &n.harmonics, &table::HARMONICS)?,
            diagnostics: subscribe(node, &n.diagnostics, &table::DIAGNOSTICS)?,
            comparison: subscribe(node, &n.comparison, &table::COMPARISON)?,
        })
    }

    /// Takes everything received: times the latency steps on the blocks and,
    /// outside the benchmark, prints one line per message.
    pub(crate) fn drain(&self, node: &Node, latency: &mut Latency) {
        let quiet = latency.active();
        while let Ok(Some((m, _))) = self.vibration.take() {
            let recv = wall_ns();
            // The first block that uses the step: the first one ending after its stamp
            // (inputs take effect from the first output sample at or after their stamp).
            let end_ns =
                m.header.stamp.as_nanos() as f64 + m.accel_px.len() as f64 / m.sample_rate_hz * 1e9;
            latency.block(end_ns, m.speed_rpm, recv);
            if !quiet {
                line(
                    json!({"kind": "vibration", "stamp_ns": m.header.stamp.as_nanos(), "recv_ns": recv,
                    "speed_rpm": m.speed_rpm, "torque_nm": m.torque_nm, "samples": m.accel_px.len(),
                    "sample_rate_hz": m.sample_rate_hz, "mesh_phase": m.mesh_phase,
                    "finite": m.accel_px.iter().chain(&m.dte_um).all(|x| x.is_finite())}),
                );
            }
        }
        while let Ok(Some((m, _))) = self.harmonics.take() {
            if !quiet {
                line(
                    json!({"kind": "harmonics", "stamp_ns": m.header.stamp.as_nanos(), "speed_rpm": m.speed_rpm,
                    "torque_nm": m.torque_nm, "mesh_frequency_hz": m.mesh_frequency_hz,
                    "spl_px_db": m.harmonics.iter().map(|h| h.spl_px_db).collect::<Vec<_>>(),
                    "spl_py_db": m.harmonics.iter().map(|h| h.spl_py_db).collect::<Vec<_>>()}),
                );
            }
        }
        while let Ok(Some((m, _))) = self.comparison.take() {
            line(
                json!({"kind": "comparison", "stamp_ns": m.header.stamp.as_nanos(), "speed_rpm": m.speed_rpm,
                "order": m.order, "measured_db": m.measured_db, "predicted_db": m.predicted_db,
                "difference_db": m.difference_db, "rms_difference_db": m.rms_difference_db}),
            );
        }
        if let Some(rosout) = node.rosout_subscription() {
            while let Ok(Some((m, _))) = rosout.take() {
                line(json!({"kind": "rosout", "level": m.level, "name": m.name, "msg": m.msg}));
            }
        }
        while let Ok(Some((m, _))) = self.diagnostics.take() {
            diagnostics_lines(m);
        }
    }
}

/// One line per status of a diagnostics message.
fn diagnostics_lines(m: DiagnosticArray) {
    for s in m.status {
        let values: serde_json::Map<String, serde_json::Value> = s
            .values
            .iter()
            .map(|kv| (kv.key.clone(), kv.value.clone().into()))
            .collect();
        line(
            json!({"kind": "diagnostics", "level": s.level, "name": s.name, "message": s.message, "values": values}),
        );
    }
}

/// `--echo`: each received block's `accel_px` × gain republished as a "measured" stream.
pub(crate) struct Echo {
    vibration: Subscription<VibrationBlock>,
    out: Publisher<Float64MultiArray>,
    gain: f64,
    /// Blocks republished.
    pub(crate) count: u64,
}

impl Echo {
    pub(crate) fn create(node: &mut Node, n: &TopicNames, topic: &str, gain: f64) -> Result<Self> {
        Ok(Echo {
            vibration: subscribe(node, &n.vibration, &table::VIBRATION)?,
            out: publisher::<Float64MultiArray>(node, topic, table::VIBRATION.qos)?,
            gain,
            count: 0,
        })
    }

    /// Republishes every block received; with `bad`, every 10th is followed by an empty one.
    pub(crate) fn forward(&mut self, bad: bool) {
        while let Ok(Some((m, _))) = self.vibration.take() {
            let data = m.accel_px.iter().map(|v| v * self.gain).collect();
            let _ = self.out.publish(Float64MultiArray {
                data,
                ..Float64MultiArray::default()
            });
            self.count += 1;
            if bad && self.count.is_multiple_of(10) {
                let _ = self.out.publish(Float64MultiArray::default());
            }
        }
    }
}

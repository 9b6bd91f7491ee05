//! Event-aligned integration grid in mesh phase (docs/model.md §8): every step ends
//! on the known event phases (pair entry/exit, stiffness kinks, pitch-point
//! crossings, tip-relief starts) so that each step sees smooth coefficients.

use crate::excitation::MeshModel;

/// The event phases τ̄ ∈ [0, 1) of one mesh cycle, sorted, 0 included.
pub fn cycle_events(mesh: &MeshModel) -> Vec<f64> {
    let pair = &mesh.pair;
    let n = pair.max_slot() as f64;
    let mut ubars = mesh.stiffness.breakpoints();
    ubars.extend([0.0, pair.contact_ratio, pair.ubar_pitch()]);
    let relief = &mesh.tip_relief;
    if relief.amount > 0.0 {
        ubars.push(pair.ubar(relief.start_roll_angle * pair.base_radius_p));
        ubars.push(pair.ubar(pair.line_of_action - relief.start_roll_angle * pair.base_radius_g));
    }
    let mut events = vec![0.0];
    for ub in ubars {
        if !(0.0..=pair.contact_ratio).contains(&ub) {
            continue;
        }
        // A slot holds ū = τ̄ + (n − i) for i = 0..=n.
        for shift in 0..=(n as usize) {
            let tau = ub - shift as f64;
            if (0.0..1.0).contains(&tau) {
                events.push(tau);
            }
        }
    }
    events.sort_by(f64::total_cmp);
    events.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    events
}

/// One integration step in phase, inside the smooth segment [seg_start, seg_end].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub start: f64,
    pub end: f64,
    pub seg_start: f64,
    pub seg_end: f64,
}

impl Step {
    /// A phase nudged into the segment, so coefficients are evaluated on the
    /// segment's side of a discontinuity.
    #[inline]
    pub fn inside(&self, phase: f64) -> f64 {
        let eps = 1e-9 * (self.seg_end - self.seg_start);
        phase.clamp(self.seg_start + eps, self.seg_end - eps)
    }

    /// [`Self::inside`] for an absolute phase in cycle `cycle` (the segment
    /// shifted by the whole cycles, then the nudge).
    #[inline]
    pub fn inside_cycle(&self, cycle: f64, phase: f64) -> f64 {
        let (lo, hi) = (cycle + self.seg_start, cycle + self.seg_end);
        let eps = 1e-9 * (hi - lo);
        phase.clamp(lo + eps, hi - eps)
    }

    /// The fraction θ ∈ [0, 1] of this step at the absolute phase `phase` of
    /// cycle `cycle`.
    #[inline]
    pub fn fraction(&self, cycle: f64, phase: f64) -> f64 {
        ((phase - cycle - self.start) / (self.end - self.start)).clamp(0.0, 1.0)
    }
}

/// Steps covering `cycles` mesh cycles from phase 0: each segment between
/// events is split into an even number (≥ 2) of equal steps no longer than
/// 1/`steps_per_cycle`, so Simpson's rule applies to each pair of steps.
pub fn period_steps(events: &[f64], cycles: u64, steps_per_cycle: usize) -> Vec<Step> {
    let mut bounds: Vec<f64> = events.to_vec();
    bounds.push(1.0);
    let mut steps = Vec::new();
    for k in 0..cycles {
        let base = k as f64;
        for w in bounds.windows(2) {
            let (a, b) = (base + w[0], base + w[1]);
            let count = (((w[1] - w[0]) * steps_per_cycle as f64 / 2.0).ceil() as usize).max(1) * 2;
            for j in 0..count {
                steps.push(Step {
                    start: a + (b - a) * j as f64 / count as f64,
                    end: a + (b - a) * (j + 1) as f64 / count as f64,
                    seg_start: a,
                    seg_end: b,
                });
            }
        }
    }
    steps
}

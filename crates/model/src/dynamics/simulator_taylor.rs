//! The Taylor-series path of [`Simulator`] (docs/model.md §8.5): blocks of a
//! model with linear coefficient pieces (see [`super::series`]) at held or
//! linearly ramped speed and torque. Steps end on every event phase and are
//! otherwise as long as the segment's [`SeriesModel::max_step`]; output samples are read
//! off each step's output polynomials, so the step length does not depend on
//! the output rate.

use super::equations::Outputs;
use super::series::{SeriesModel, StepDrive, StepSeries};
use super::simulator::{DriveRamp, SimState, Simulator};

impl Simulator<'_> {
    /// Whether a block under `drive` goes through the Taylor-series path: the
    /// system is of its class and the speed stays positive.
    pub(super) fn series_applies(&self, drive: &DriveRamp) -> bool {
        drive.speed_start_rpm > 0.0 && drive.speed_end_rpm > 0.0 && self.series_model().is_some()
    }

    /// [`Simulator::advance_phased`] by Taylor-series steps; `sink` gets each
    /// sample's mesh phase with its outputs.
    pub(super) fn advance_series(
        &self,
        sim: &mut SimState,
        drive: &DriveRamp,
        dt: f64,
        samples: usize,
        mut sink: impl FnMut(f64, &Outputs),
    ) {
        let model = self
            .series_model()
            .expect("advance_series runs where series_applies");
        let bounds = &model.lin.bounds;
        let segments = bounds.len() - 1;
        let span = dt * samples as f64;
        let law = self.block_law(sim, drive, span);
        let end_phase = law.phase(span);
        let mut cycle = sim.phase.floor();
        let tau0 = sim.phase - cycle;
        let mut j = bounds
            .partition_point(|&e| e <= tau0)
            .saturating_sub(1)
            .min(segments - 1);
        let (mut s, mut next) = (0.0, 0);
        let mut state = sim.state;
        let mut series = StepSeries::default();
        loop {
            let seg_end = cycle + bounds[j + 1];
            let last = seg_end >= end_phase;
            let s1 = if last {
                span
            } else {
                law.time_of(seg_end).clamp(s, span)
            };
            if s1 > s {
                let n = ((s1 - s) / model.max_step[j]).ceil().max(1.0) as usize;
                let h = (s1 - s) / n as f64;
                for m in 0..n {
                    let t0 = s + h * m as f64;
                    let t1 = if m + 1 == n { s1 } else { t0 + h };
                    let step = StepDrive {
                        tau: law.phase(t0) - cycle,
                        mesh_rate: law.per_omega() * law.omega(t0),
                        mesh_accel: law.per_omega() * law.alpha(),
                        torque: law.torque(t0),
                        torque_rate: law.torque_rate(),
                    };
                    series.fill(
                        &model.lin.c,
                        &model.sums[j],
                        model.sine.as_ref(),
                        &step,
                        &state,
                        h,
                        self.reports,
                    );
                    while next < samples && (next as f64 * dt < t1 || (last && m + 1 == n)) {
                        let at = next as f64 * dt;
                        let sigma = (at - t0) / h;
                        let y =
                            series.outputs_at(&model.lin.c, sigma, law.torque(at), self.reports);
                        sink(law.phase(at), &y);
                        next += 1;
                    }
                    state = series.end();
                }
            }
            if last {
                break;
            }
            s = s1;
            j += 1;
            if j == segments {
                j = 0;
                cycle += 1.0;
            }
        }
        sim.state = state;
        sim.phase = end_phase;
        sim.time += span;
    }

    /// The system's [`SeriesModel`], made on first use and kept with the cache.
    pub(super) fn series_model(&self) -> Option<&SeriesModel> {
        self.series
            .get_or_init(|| SeriesModel::new(self.system))
            .as_ref()
    }
}

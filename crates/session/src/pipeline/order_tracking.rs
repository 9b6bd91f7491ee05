//! Order tracking (docs/model.md §8): samples taken at uniform times carry their mesh
//! phase; harmonics are Fourier integrals in mesh phase over whole revolutions
//! of the pinion, so mesh harmonics are exact whatever the speed does.

use std::collections::VecDeque;

use rustfft::num_complex::Complex;

/// One output sample with the mesh phase it was taken at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseSample<const N: usize> {
    /// Mesh phase Φ, mesh cycles.
    pub phase: f64,
    /// Model time of the sample, s.
    pub time: f64,
    pub values: [f64; N],
}

/// e^{−2πiΦ} of mesh phase Φ (cycles), the first-harmonic twiddle of the
/// Fourier integrals.
fn twiddle(phase: f64) -> Complex<f64> {
    Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * phase.fract())
}

/// A sliding window of the last `revolutions` pinion revolutions of N channels.
#[derive(Debug, Clone)]
pub struct OrderTracker<const N: usize> {
    /// Mesh cycles per window: revolutions × z_p.
    cycles: usize,
    /// The samples with their twiddles, computed once when pushed (a window
    /// is summed at every report, so each sample several times).
    samples: VecDeque<(PhaseSample<N>, Complex<f64>)>,
}

impl<const N: usize> OrderTracker<N> {
    /// A tracker over `revolutions` pinion revolutions of a `teeth`-tooth pinion.
    pub fn new(revolutions: usize, teeth: u32) -> Self {
        OrderTracker {
            cycles: revolutions * teeth as usize,
            samples: VecDeque::new(),
        }
    }

    /// Add a sample; phases must not decrease.
    pub fn push(&mut self, sample: PhaseSample<N>) {
        self.samples.push_back((sample, twiddle(sample.phase)));
        // Keep one sample before the window start for interpolation.
        let newest = sample.phase;
        while self.samples.len() > 2 && self.samples[1].0.phase < newest - self.cycles as f64 {
            self.samples.pop_front();
        }
    }

    /// Forget every sample (e.g. after an input gap).
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// True when the window holds whole revolutions.
    pub fn is_full(&self) -> bool {
        match (self.samples.front(), self.samples.back()) {
            (Some(a), Some(b)) => b.0.phase - a.0.phase >= self.cycles as f64,
            _ => false,
        }
    }

    /// The last whole window: the index of its first sample at or after its
    /// start phase, and the interpolation weight of the start between the
    /// sample before and that one (None when the start is a sample).
    fn window_start(&self) -> Option<(usize, Option<f64>)> {
        if !self.is_full() {
            return None;
        }
        let start = self.samples.back()?.0.phase - self.cycles as f64;
        let k = self.samples.partition_point(|s| s.0.phase < start);
        let w = (k > 0 && self.samples[k].0.phase > start).then(|| {
            let (a, b) = (&self.samples[k - 1].0, &self.samples[k].0);
            (start - a.phase) / (b.phase - a.phase)
        });
        Some((k, w))
    }

    /// Model times of the start and the end of the last whole window, s
    /// (None until full): its start interpolated in phase as the values are.
    pub fn window_times(&self) -> Option<(f64, f64)> {
        let (k, w) = self.window_start()?;
        let start = match w {
            Some(w) => {
                let (a, b) = (&self.samples[k - 1].0, &self.samples[k].0);
                a.time + w * (b.time - a.time)
            }
            None => self.samples[k].0.time,
        };
        Some((start, self.samples.back()?.0.time))
    }

    /// Model time of the oldest sample kept, s.
    pub fn oldest_time(&self) -> Option<f64> {
        self.samples.front().map(|s| s.0.time)
    }

    /// Mesh cycles in a window (revolutions × pinion teeth).
    pub fn cycles(&self) -> usize {
        self.cycles
    }

    /// Complex single-sided amplitudes of mesh harmonics 1..=count for every
    /// channel over the last whole window (None until the window is full):
    /// X_n = (2/C) ∫ y(Φ) e^{−2πi nΦ} dΦ over the last C mesh cycles, by the
    /// trapezoidal rule on the samples' own phases (the DFT itself when the
    /// speed is constant), so no resampling filter colours the harmonics. The
    /// rule is summed point by point, each point weighted by half the phase
    /// span of its two neighbours.
    pub fn mesh_harmonics(&self, count: usize) -> Option<Vec<[Complex<f64>; N]>> {
        let (k, w) = self.window_start()?;
        let start = self.samples.back()?.0.phase - self.cycles as f64;
        // The window's points: its start, interpolated between the samples
        // around it, then every sample from the first after it.
        let opening = w.map(|w| {
            let (a, b) = (&self.samples[k - 1].0, &self.samples[k].0);
            let values: [f64; N] =
                std::array::from_fn(|c| a.values[c] + w * (b.values[c] - a.values[c]));
            (start, values, twiddle(start))
        });
        let points = opening.into_iter().chain(
            self.samples
                .range(k..)
                .map(|(s, tw)| (s.phase, s.values, *tw)),
        );
        let mut acc = vec![[Complex::new(0.0, 0.0); N]; count];
        let mut add = |base: Complex<f64>, values: &[f64; N], weight: f64| {
            let mut tw = base;
            for row in acc.iter_mut() {
                for (a, v) in row.iter_mut().zip(values) {
                    *a += tw * (weight * v);
                }
                tw *= base;
            }
        };
        type Point<const N: usize> = (f64, [f64; N], Complex<f64>);
        let (mut before, mut current): (Option<f64>, Option<Point<N>>) = (None, None);
        for point in points {
            if let Some((p, v, tw)) = current {
                add(tw, &v, 0.5 * (point.0 - before.unwrap_or(p)));
                before = Some(p);
            }
            current = Some(point);
        }
        if let Some((p, v, tw)) = current {
            add(tw, &v, 0.5 * (p - before.unwrap_or(p)));
        }
        let scale = 2.0 / self.cycles as f64;
        for row in acc.iter_mut() {
            for a in row.iter_mut() {
                *a *= scale;
            }
        }
        Some(acc)
    }
}

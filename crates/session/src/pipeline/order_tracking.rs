//! Order tracking (docs/model.md §8): samples taken at uniform times carry their mesh
//! phase; harmonics are Fourier integrals in mesh phase over whole revolutions
//! of the pinion, so mesh harmonics are exact whatever the speed does.

use std::collections::VecDeque;

use rustfft::num_complex::Complex;

use super::harmonic_sums::{ChunkSums, HarmonicSums};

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
/// Fourier integrals. With u = Φ − ⌊Φ⌋ = q/4 + r, q an integer and |r| ≤ 1/8,
/// sin and cos of x = 2πr (|x| ≤ π/4) come from their Taylor series through
/// x¹⁷ and x¹⁶ (the next terms are below 1e-17), then the quarter turns q:
/// within a few ulp of `sin_cos`, at a fraction of its cost per sample.
fn twiddle(phase: f64) -> Complex<f64> {
    /// (−1)^k / (2k+1)! and (−1)^k / (2k)!, k = 8 … 0.
    const SIN: [f64; 9] = [
        1.0 / 355_687_428_096_000.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 39_916_800.0,
        1.0 / 362_880.0,
        -1.0 / 5_040.0,
        1.0 / 120.0,
        -1.0 / 6.0,
        1.0,
    ];
    const COS: [f64; 9] = [
        1.0 / 20_922_789_888_000.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 479_001_600.0,
        -1.0 / 3_628_800.0,
        1.0 / 40_320.0,
        -1.0 / 720.0,
        1.0 / 24.0,
        -1.0 / 2.0,
        1.0,
    ];
    let u = phase - phase.floor();
    let q = (4.0 * u).round();
    let x = 2.0 * std::f64::consts::PI * (u - 0.25 * q);
    let x2 = x * x;
    let horner = |c: &[f64; 9]| c.iter().fold(0.0, |acc: f64, &k| acc.mul_add(x2, k));
    let (sin, cos) = (x * horner(&SIN), horner(&COS));
    // e^{−iθ} = (cos θ, −sin θ) with θ = q·π/2 + x.
    match q as u8 & 3 {
        0 => Complex::new(cos, -sin),
        1 => Complex::new(-sin, -cos),
        2 => Complex::new(-cos, sin),
        _ => Complex::new(sin, cos),
    }
}

/// A sliding window of the last `revolutions` pinion revolutions of N channels.
#[derive(Debug, Clone)]
pub struct OrderTracker<const N: usize> {
    /// Mesh cycles per window: revolutions × z_p.
    cycles: usize,
    /// The samples with their twiddles, computed once when pushed (a window's
    /// first and last points and ragged ends are summed at every report).
    samples: VecDeque<(PhaseSample<N>, Complex<f64>)>,
    /// Samples pushed since the tracker was made (the next one's index).
    pushed: u64,
    /// The inner samples' sums, chunk by chunk.
    sums: ChunkSums<N>,
}

impl<const N: usize> OrderTracker<N> {
    /// A tracker over `revolutions` pinion revolutions of a `teeth`-tooth
    /// pinion, made for reports of mesh harmonics 1..=`harmonics` (more cost
    /// a sum over every sample of the window).
    pub fn new(revolutions: usize, teeth: u32, harmonics: usize) -> Self {
        OrderTracker {
            cycles: revolutions * teeth as usize,
            samples: VecDeque::new(),
            pushed: 0,
            sums: ChunkSums::new(harmonics),
        }
    }

    /// Add a sample; phases must not decrease.
    pub fn push(&mut self, sample: PhaseSample<N>) {
        self.samples.push_back((sample, twiddle(sample.phase)));
        self.pushed += 1;
        // The sample before this one now has both neighbours: its inner weight.
        let n = self.samples.len();
        if n >= 3 {
            let (mid, tw) = &self.samples[n - 2];
            let weight = self.inner_weight(n - 2);
            self.sums.push(self.pushed - 2, *tw, &mid.values, weight);
        }
        // Keep one sample before the window start for interpolation.
        let newest = sample.phase;
        while self.samples.len() > 2 && self.samples[1].0.phase < newest - self.cycles as f64 {
            self.samples.pop_front();
        }
        self.sums.forget_before(self.first_index());
    }

    /// The trapezoidal weight of kept sample `i` between two kept neighbours,
    /// cycles: half the phase span from the one before to the one after.
    fn inner_weight(&self, i: usize) -> f64 {
        0.5 * (self.samples[i + 1].0.phase - self.samples[i - 1].0.phase)
    }

    /// Global index of the oldest sample kept.
    fn first_index(&self) -> u64 {
        self.pushed - self.samples.len() as u64
    }

    /// Forget every sample (e.g. after an input gap).
    pub fn clear(&mut self) {
        self.samples.clear();
        self.sums.clear();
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
    /// speed is constant), so no resampling filter colours the harmonics. Each
    /// point is weighted by half the phase span of its two neighbours; the
    /// inner samples' terms come from [`ChunkSums`], summed once per sample.
    pub fn mesh_harmonics(&self, count: usize) -> Option<Vec<[Complex<f64>; N]>> {
        let (k, w) = self.window_start()?;
        let last = self.samples.len() - 1;
        let start = self.samples[last].0.phase - self.cycles as f64;
        let at = |i: usize| &self.samples[i];
        let mut acc = HarmonicSums::zero(count);
        // The window's points: its start, interpolated between the samples
        // around it, then every sample from the first after it (k).
        let mut before_k = at(k).0.phase;
        if let Some(w) = w {
            let (a, b) = (&at(k - 1).0, &at(k).0);
            let values: [f64; N] =
                std::array::from_fn(|c| a.values[c] + w * (b.values[c] - a.values[c]));
            acc.add(twiddle(start), &values, 0.5 * (b.phase - start));
            before_k = start;
        }
        let (first, tw_first) = at(k);
        if k == last {
            acc.add(*tw_first, &first.values, 0.5 * (first.phase - before_k));
        } else {
            acc.add(
                *tw_first,
                &first.values,
                0.5 * (at(k + 1).0.phase - before_k),
            );
            // The inner samples k+1 .. last−1: the kept chunks, the rest one by one.
            let inner = |acc: &mut HarmonicSums<N>, range: std::ops::Range<usize>| {
                for i in range {
                    let (s, tw) = at(i);
                    acc.add(*tw, &s.values, self.inner_weight(i));
                }
            };
            let base = self.first_index();
            let (lo, hi) = (base + k as u64 + 1, base + last as u64);
            let local = |index: u64| (index - base) as usize;
            match self.sums.add_inside(&mut acc, lo, hi) {
                Some((a, b)) => {
                    inner(&mut acc, local(lo)..local(a));
                    inner(&mut acc, local(b)..local(hi));
                }
                None => inner(&mut acc, local(lo)..local(hi)),
            }
            let (end, tw_end) = at(last);
            acc.add(
                *tw_end,
                &end.values,
                0.5 * (end.phase - at(last - 1).0.phase),
            );
        }
        Some(acc.amplitudes(2.0 / self.cycles as f64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twiddle_agrees_with_sin_cos() {
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            // Phases across many cycles, on and between the quarter turns.
            let phase = i as f64 * 0.001_234_567 + if i % 7 == 0 { 0.125 } else { 0.0 };
            let exact = Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * phase.fract());
            worst = worst.max((twiddle(phase) - exact).norm());
        }
        assert!(worst < 1e-15, "largest deviation {worst:e}");
    }

    /// A run-up's samples of two channels, with harmonic content.
    fn chirp(i: usize) -> PhaseSample<2> {
        let time = i as f64 / 51_200.0;
        let phase = 400.0 * time + 900.0 * time * time;
        let tau = 2.0 * std::f64::consts::PI * phase;
        PhaseSample {
            phase,
            time,
            values: [
                (tau + 0.3).sin() + 0.2 * (3.0 * tau).cos(),
                0.5 + (2.0 * tau).sin(),
            ],
        }
    }

    #[test]
    fn chunked_sums_match_the_sample_by_sample_rule() {
        // A tracker made for 4 harmonics sums its chunks; asked for 4 from one
        // made for none, the whole window is summed sample by sample.
        let (mut chunked, mut direct) = (OrderTracker::new(3, 28, 4), OrderTracker::new(3, 28, 0));
        let (mut compared, mut reordered) = (0, false);
        for i in 0..60_000 {
            if i == 25_000 {
                chunked.clear();
                direct.clear();
            }
            chunked.push(chirp(i));
            direct.push(chirp(i));
            if i % 997 == 0 {
                let (a, b) = (chunked.mesh_harmonics(4), direct.mesh_harmonics(4));
                assert_eq!(a.is_some(), b.is_some());
                let (Some(a), Some(b)) = (a, b) else { continue };
                for (ra, rb) in a.iter().zip(&b) {
                    for (x, y) in ra.iter().zip(rb) {
                        assert!((x - y).norm() <= 1e-12 * (1.0 + y.norm()), "{x} vs {y}");
                        reordered |= x != y;
                    }
                }
                compared += 1;
            }
        }
        assert!(compared > 40, "{compared} windows compared");
        // (Summed in another order: the chunks were used.)
        assert!(reordered);
        // The fundamental of channel 0 is there: amplitude 1.
        let last = chunked.mesh_harmonics(4).unwrap();
        assert!(
            (last[0][0].norm() - 1.0).abs() < 1e-3,
            "{}",
            last[0][0].norm()
        );
        assert!(
            (last[1][1].norm() - 1.0).abs() < 1e-3,
            "{}",
            last[1][1].norm()
        );
    }
}

//! Time offset between the measured and the predicted stream by
//! cross-correlation (FFT), refined to a fraction of a sample on the
//! band-limited interpolation of the correlation (its spectrum evaluated at
//! a fractional lag, Newton steps to where its slope vanishes). Periodic
//! streams (constant speed) correlate almost equally a mesh period apart:
//! among the refined peaks within 1 % of the highest the smallest delay is
//! taken.

use std::cell::RefCell;
use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use super::order::Interpolator;
use super::signal::Signal;
use super::CompareError;

/// The estimated offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alignment {
    /// How much later the measured stream is than the predicted one, s
    /// (measured(t) ≈ predicted(t − delay)).
    pub delay_s: f64,
    /// The same in samples of the predicted stream.
    pub delay_samples: f64,
    /// Normalised correlation at the peak, in [−1, 1].
    pub correlation: f64,
}

/// At most this many samples of the predicted stream are correlated.
pub const MAX_CORRELATED: usize = 1 << 19;
/// At most this many lags (samples of the predicted stream) are searched
/// each way: bounds the FFT to a few 10⁶ points whatever `--max-delay` and
/// the rate.
pub const MAX_LAG: usize = 1 << 20;

/// The first and last time of each signal as text, for errors.
pub(crate) fn span(s: &Signal) -> String {
    format!(
        "{} covers {:.3}–{:.3} s",
        s.name,
        s.clock_s(s.t0),
        s.clock_s(s.end())
    )
}

/// Estimates the delay of `measured` relative to `predicted`, searching
/// lags within ±`max_delay_s`. Uses up to [`MAX_CORRELATED`] samples from
/// the middle of the common span (gaps count as zero). Fails when the
/// streams do not overlap by more than twice the search range.
pub fn estimate_delay(
    measured: &Signal,
    predicted: &Signal,
    max_delay_s: f64,
) -> Result<Alignment, CompareError> {
    let fs = predicted.fs;
    let lags = (max_delay_s * fs).ceil();
    if !(0.0..=MAX_LAG as f64).contains(&lags) {
        return Err(CompareError::Option(format!(
            "--max-delay {} s is {} samples at {} Hz; accepted at most {MAX_LAG} samples ({:.3} s at this rate)",
            super::short_number(max_delay_s),
            super::short_number(lags),
            super::short_number(fs),
            MAX_LAG as f64 / fs
        )));
    }
    let lag_max = lags as usize;
    let start = measured.t0.max(predicted.t0);
    let end = measured.end().min(predicted.end());
    // No overlap (or NaN) counts as 0.
    let overlap = ((end - start) * fs).floor().max(0.0);
    if overlap < (2 * lag_max + 64) as f64 {
        return Err(CompareError::Overlap(format!(
            "{} and {} overlap by {:.3} s; accepted more than {:.3} s (twice --max-delay plus 64 samples)",
            span(measured),
            span(predicted),
            (end - start).max(0.0),
            (2 * lag_max + 64) as f64 / fs
        )));
    }
    let m = ((overlap as usize) - 2 * lag_max).min(MAX_CORRELATED);
    // Predicted excerpt p[i] at t_i = mid − m/2 + i/fs; measured excerpt
    // q[j] at t_i − lag_max/fs + j/fs, on the predicted rate.
    let first = ((0.5 * (start + end) - predicted.t0) * fs - 0.5 * m as f64).round() as usize;
    let p = &predicted.samples[first..first + m];
    let t_first = predicted.t0 + first as f64 / fs;
    let same_grid = measured.fs == fs && {
        let x = (t_first - measured.t0) * fs;
        (x - x.round()).abs() < 1e-6
    };
    let q_len = m + 2 * lag_max;
    let n = (q_len + m).next_power_of_two();
    let mut ws = Workspace::take(n);
    ws.q.clear();
    if same_grid {
        let j0 = ((t_first - measured.t0) * fs).round() as i64 - lag_max as i64;
        ws.q.extend((0..q_len as i64).map(|j| {
            let k = j0 + j;
            if k >= 0 && (k as usize) < measured.samples.len() {
                measured.samples[k as usize]
            } else {
                0.0
            }
        }));
    } else {
        let interp = Interpolator::default();
        ws.q.extend((0..q_len).map(|j| {
            let t = t_first + (j as f64 - lag_max as f64) / fs;
            interp.at(measured, t)
        }));
    }
    let (r, k, peak) = ws.correlate(p, lag_max);
    let energy = |v: &[f64]| v.iter().map(|x| clean(*x).powi(2)).sum::<f64>();
    let ep = energy(p);
    let eq = energy(&ws.q[k..k + m]);
    ws.put_back();
    let correlation = if ep > 0.0 && eq > 0.0 {
        r / (ep * eq).sqrt()
    } else {
        0.0
    };
    let delay_samples = peak - lag_max as f64;
    Ok(Alignment {
        delay_s: delay_samples / fs,
        delay_samples,
        correlation,
    })
}

/// A gap (or any non-finite sample) counts as 0 in the correlation.
fn clean(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// The FFTs of one length n (points) and the buffers of a correlation,
/// kept by each thread from one comparison to the next: a process comparing
/// bag after bag (a fleet run's Dask worker) plans the FFTs and faults their
/// pages in once, not per bag. At 51.2 kHz and the default `--max-delay`, n
/// is 2²⁰ for a 10 s bag (2²¹ from about 10.4 s of overlap on): the
/// twiddles of each plan are 14.7 MB, each transform buffer and the scratch
/// 16.8 MB, so a thread keeps about 85 MB after its first comparison (twice
/// that at 2²¹). Dask's workers set `MALLOC_TRIM_THRESHOLD_`, which makes
/// glibc map every allocation above 128 kB afresh, so without the workspace
/// each bag faulted these in again (48,800 minor faults per task, 14,200
/// with it). The same plans and the same arithmetic as fresh ones: the
/// results do not depend on what ran before.
struct Workspace {
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    /// The measured excerpt's transform, then the inverse: the correlation.
    a: Vec<Complex<f64>>,
    /// The predicted excerpt's transform, then the cross-spectrum.
    b: Vec<Complex<f64>>,
    /// Scratch of the in-place transforms.
    scratch: Vec<Complex<f64>>,
    /// The measured excerpt, m/s² (its samples on the predicted grid).
    q: Vec<f64>,
}

thread_local! {
    /// This thread's workspace of its last correlation (None while one runs).
    static WORKSPACE: RefCell<Option<Workspace>> = const { RefCell::new(None) };
}

impl Workspace {
    /// This thread's workspace for `n` points: the kept one when it has that
    /// length, else new plans and buffers (the old ones dropped first).
    fn take(n: usize) -> Workspace {
        let kept = WORKSPACE.with(|w| w.borrow_mut().take());
        if let Some(ws) = kept.filter(|ws| ws.fwd.len() == n) {
            return ws;
        }
        let mut planner = FftPlanner::<f64>::new();
        let (fwd, inv) = (planner.plan_fft_forward(n), planner.plan_fft_inverse(n));
        let zero = Complex::new(0.0, 0.0);
        let scratch_len = fwd
            .get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len());
        Workspace {
            a: vec![zero; n],
            b: vec![zero; n],
            scratch: vec![zero; scratch_len],
            q: Vec::new(),
            fwd,
            inv,
        }
    }

    /// Keeps the workspace for this thread's next correlation.
    fn put_back(self) {
        WORKSPACE.with(|w| *w.borrow_mut() = Some(self));
    }

    /// The cross-correlation r[k] = Σ_i q[i + k] p[i] of `self.q` and `p`
    /// for k = 0..=2·`lag_max` (lag k − `lag_max`, samples), and the peak
    /// taken ([`pick_peak`]): (r at its index, the index, the refined lag).
    fn correlate(&mut self, p: &[f64], lag_max: usize) -> (f64, usize, f64) {
        let n = self.a.len();
        let padded = |v: &[f64], i: usize| Complex::new(v.get(i).copied().map_or(0.0, clean), 0.0);
        for (i, c) in self.a.iter_mut().enumerate() {
            *c = padded(&self.q, i);
        }
        for (i, c) in self.b.iter_mut().enumerate() {
            *c = padded(p, i);
        }
        self.fwd
            .process_with_scratch(&mut self.a, &mut self.scratch);
        self.fwd
            .process_with_scratch(&mut self.b, &mut self.scratch);
        for (x, y) in self.a.iter_mut().zip(&self.b) {
            *x *= y.conj();
        }
        self.b.copy_from_slice(&self.a);
        self.inv
            .process_with_scratch(&mut self.a, &mut self.scratch);
        let r: Vec<f64> = self.a[..=2 * lag_max]
            .iter()
            .map(|c| c.re / n as f64)
            .collect();
        let (k, peak) = pick_peak(&r, &self.b, lag_max);
        (r[k], k, peak)
    }
}

/// The correlation r(τ) at a fractional lag τ (samples) and its first two
/// derivatives, from the cross-spectrum `c` (length n) of which r[k] is the
/// inverse DFT / n: the band-limited interpolation of r[k].
fn correlation_at(c: &[Complex<f64>], tau: f64) -> (f64, f64, f64) {
    let n = c.len();
    let step = std::f64::consts::TAU / n as f64;
    let (mut r, mut d1, mut d2) = (0.0, 0.0, 0.0);
    for (j, cj) in c.iter().enumerate() {
        // Signed frequency index: the upper half are negative frequencies.
        let f = if 2 * j < n {
            j as f64
        } else {
            j as f64 - n as f64
        };
        let w = f * step;
        let v = cj * Complex::from_polar(1.0, w * tau);
        r += v.re;
        d1 -= v.im * w;
        d2 -= v.re * w * w;
    }
    let scale = 1.0 / n as f64;
    (r * scale, d1 * scale, d2 * scale)
}

/// The peak of the interpolated correlation near the local maximum `k` of
/// r: (lag, value), from Newton steps kept within ±1 sample of `k`.
fn refine(r: &[f64], c: &[Complex<f64>], k: usize) -> (f64, f64) {
    let mut tau = k as f64;
    if k > 0 && k + 1 < r.len() {
        let den = r[k - 1] - 2.0 * r[k] + r[k + 1];
        if den < 0.0 {
            tau += (0.5 * (r[k - 1] - r[k + 1]) / den).clamp(-0.5, 0.5);
        }
    }
    for _ in 0..4 {
        let (_, d1, d2) = correlation_at(c, tau);
        if d2 >= 0.0 {
            break;
        }
        tau = (tau - d1 / d2).clamp(k as f64 - 1.0, k as f64 + 1.0);
    }
    (tau, correlation_at(c, tau).0)
}

/// At most this many peaks are refined when looking for the smallest delay.
const MAX_REFINED: usize = 32;

/// The correlation peak taken (index into `r` and refined lag): the highest
/// refined peak, or the one of smallest |lag − `lag_max`| whose refined value
/// is within 1 % of it (periodic streams). Candidates are local maxima of r
/// above half its top (sampling can lower a peak by up to that much).
fn pick_peak(r: &[f64], c: &[Complex<f64>], lag_max: usize) -> (usize, f64) {
    let top_k = (0..r.len())
        .max_by(|&a, &b| r[a].total_cmp(&r[b]))
        .unwrap_or(lag_max);
    let (top_tau, top) = refine(r, c, top_k);
    let mut near: Vec<usize> = (0..r.len())
        .filter(|&k| {
            r[k] >= 0.5 * r[top_k]
                && (k == 0 || r[k] >= r[k - 1])
                && (k + 1 == r.len() || r[k] >= r[k + 1])
                && k.abs_diff(lag_max) < top_k.abs_diff(lag_max)
        })
        .collect();
    near.sort_by_key(|&k| k.abs_diff(lag_max));
    for &k in near.iter().take(MAX_REFINED) {
        let (tau, value) = refine(r, c, k);
        if value >= top - 0.01 * top.abs() {
            return (k, tau);
        }
    }
    (top_k, top_tau)
}

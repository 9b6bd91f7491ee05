//! Time offset between the measured and the predicted stream by
//! cross-correlation (FFT), refined to a fraction of a sample on the
//! band-limited interpolation of the correlation (its spectrum evaluated at
//! a fractional lag, Newton steps to where its slope vanishes). Periodic
//! streams (constant speed) correlate almost equally a mesh period apart:
//! among the refined peaks within 1 % of the highest the smallest delay is
//! taken.

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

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
    let p: Vec<f64> = predicted.samples[first..first + m].to_vec();
    let t_first = predicted.t0 + first as f64 / fs;
    let interp = Interpolator::default();
    let same_grid = measured.fs == fs && {
        let x = (t_first - measured.t0) * fs;
        (x - x.round()).abs() < 1e-6
    };
    let q_len = m + 2 * lag_max;
    let q: Vec<f64> = if same_grid {
        let j0 = ((t_first - measured.t0) * fs).round() as i64 - lag_max as i64;
        (0..q_len as i64)
            .map(|j| {
                let k = j0 + j;
                if k >= 0 && (k as usize) < measured.samples.len() {
                    measured.samples[k as usize]
                } else {
                    0.0
                }
            })
            .collect()
    } else {
        (0..q_len)
            .map(|j| {
                let t = t_first + (j as f64 - lag_max as f64) / fs;
                interp.at(measured, t)
            })
            .collect()
    };
    let clean = |v: f64| if v.is_finite() { v } else { 0.0 };
    let n = (q_len + m).next_power_of_two();
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(n);
    let inv = planner.plan_fft_inverse(n);
    let mut a: Vec<Complex<f64>> = (0..n)
        .map(|i| Complex::new(q.get(i).copied().map_or(0.0, clean), 0.0))
        .collect();
    let mut b: Vec<Complex<f64>> = (0..n)
        .map(|i| Complex::new(p.get(i).copied().map_or(0.0, clean), 0.0))
        .collect();
    fwd.process(&mut a);
    fwd.process(&mut b);
    for (x, y) in a.iter_mut().zip(&b) {
        *x *= y.conj();
    }
    let spectrum = a.clone();
    inv.process(&mut a);
    // r[k] = Σ_i q[i + k] p[i], k = 0..=2·lag_max ↔ lag k − lag_max.
    let r: Vec<f64> = a[..=2 * lag_max].iter().map(|c| c.re / n as f64).collect();
    let (k, peak) = pick_peak(&r, &spectrum, lag_max);
    let energy = |v: &[f64]| v.iter().map(|x| clean(*x).powi(2)).sum::<f64>();
    let ep = energy(&p);
    let eq = energy(&q[k..k + m]);
    let correlation = if ep > 0.0 && eq > 0.0 {
        r[k] / (ep * eq).sqrt()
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

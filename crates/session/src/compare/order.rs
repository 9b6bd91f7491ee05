//! Order analysis of two signals on a common mesh-phase grid (docs/model.md §2,
//! §8): pinion revolutions from the recorded speed, consecutive windows of
//! whole revolutions, each signal resampled onto an equal-phase grid by
//! windowed-sinc interpolation and transformed by one FFT, giving the
//! single-sided peak amplitude at every shaft order (mesh harmonic n is shaft
//! order n·z_p).

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use super::signal::{Signal, Track};
use super::CompareError;

/// Settings of the order analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderSettings {
    /// Pinion teeth z_p.
    pub teeth: u32,
    /// Pinion revolutions per window.
    pub revolutions: usize,
    /// Mesh harmonics analysed, 1..=harmonics.
    pub harmonics: usize,
    /// Largest accepted (max − min) / mean of the speed within a window;
    /// windows above it are skipped as unsteady.
    pub max_speed_variation: f64,
}

impl Default for OrderSettings {
    fn default() -> Self {
        OrderSettings {
            teeth: 28,
            revolutions: 10,
            harmonics: 5,
            max_speed_variation: 0.1,
        }
    }
}

/// Shaft-order amplitudes of both signals over one window.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Start and end time, s (in the predicted signal's clock).
    pub start_s: f64,
    pub end_s: f64,
    /// Mean pinion speed over the window, rpm.
    pub speed_rpm: f64,
    /// Mean torque over the window, N·m (NaN without a torque track).
    pub torque_nm: f64,
    /// Peak amplitudes at shaft orders 1..=harmonics·z_p, m/s²: measured.
    pub measured: Vec<f64>,
    /// The same for the predicted signal, m/s².
    pub predicted: Vec<f64>,
}

impl Window {
    /// Peak amplitudes (measured, predicted) of mesh harmonic `n` (from 1), m/s².
    pub fn harmonic(&self, n: usize, teeth: u32) -> (f64, f64) {
        let k = n * teeth as usize - 1;
        (self.measured[k], self.predicted[k])
    }
}

/// What the order analysis produced and what it skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderAnalysis {
    /// The windows analysed, in time order.
    pub windows: Vec<Window>,
    /// Windows skipped because the speed varied too much within them.
    pub skipped_unsteady: usize,
    /// Windows skipped because a signal had a gap (or ended) in them.
    pub skipped_gaps: usize,
}

/// Pinion revolutions as a function of time, from a speed track in rpm
/// (linear between stamps, held outside them).
#[derive(Debug, Clone)]
pub struct PhaseMap {
    times: Vec<f64>,
    /// Speed at each stamp, rev/s.
    speeds: Vec<f64>,
    /// Revolutions at each stamp (0 at the first).
    revs: Vec<f64>,
}

impl PhaseMap {
    /// The map of `speed` (rpm). Fails unless every speed is positive and finite.
    pub fn new(speed: &Track) -> Result<PhaseMap, CompareError> {
        if speed.times.is_empty() {
            return Err(CompareError::Speed("the speed track is empty".into()));
        }
        if let Some((t, v)) = speed
            .times
            .iter()
            .zip(&speed.values)
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(CompareError::Speed(format!(
                "{} is {v} rpm at t = {t:.3} s; order tracking needs a positive speed",
                speed.name
            )));
        }
        let speeds: Vec<f64> = speed.values.iter().map(|v| v / 60.0).collect();
        let mut revs = Vec::with_capacity(speeds.len());
        let mut acc = 0.0;
        for i in 0..speeds.len() {
            if i > 0 {
                acc += 0.5 * (speeds[i] + speeds[i - 1]) * (speed.times[i] - speed.times[i - 1]);
            }
            revs.push(acc);
        }
        Ok(PhaseMap {
            times: speed.times.clone(),
            speeds,
            revs,
        })
    }

    /// Revolutions at time `t`.
    pub fn revs_at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&s| s <= t);
        if i == 0 {
            return (t - self.times[0]) * self.speeds[0];
        }
        let (t0, r0, a) = (self.times[i - 1], self.revs[i - 1], self.speeds[i - 1]);
        if i == self.times.len() {
            return r0 + (t - t0) * a;
        }
        let b = (self.speeds[i] - a) / (self.times[i] - t0);
        let tau = t - t0;
        r0 + a * tau + 0.5 * b * tau * tau
    }

    /// Time at which the revolutions reach `r`, searching forward from
    /// segment `*hint` (updated), so increasing queries cost O(1) each.
    pub fn time_at(&self, r: f64, hint: &mut usize) -> f64 {
        let n = self.times.len();
        if r < self.revs[0] {
            return self.times[0] + (r - self.revs[0]) / self.speeds[0];
        }
        while *hint + 1 < n && self.revs[*hint + 1] <= r {
            *hint += 1;
        }
        let i = *hint;
        let (t0, r0, a) = (self.times[i], self.revs[i], self.speeds[i]);
        let d = r - r0;
        if i + 1 == n {
            return t0 + d / a;
        }
        let b = (self.speeds[i + 1] - a) / (self.times[i + 1] - t0);
        // Root of a τ + b τ²/2 = d in its stable form.
        let disc = (a * a + 2.0 * b * d).max(0.0);
        t0 + 2.0 * d / (a + disc.sqrt())
    }

    /// Smallest and largest speed (rpm) over [t0, t1].
    pub fn speed_range(&self, t0: f64, t1: f64) -> (f64, f64) {
        let at = |t: f64| {
            let i = self.times.partition_point(|&s| s <= t);
            if i == 0 {
                self.speeds[0]
            } else if i == self.times.len() {
                self.speeds[i - 1]
            } else {
                let w = (t - self.times[i - 1]) / (self.times[i] - self.times[i - 1]);
                self.speeds[i - 1] + w * (self.speeds[i] - self.speeds[i - 1])
            }
        };
        let (mut lo, mut hi) = (at(t0).min(at(t1)), at(t0).max(at(t1)));
        let a = self.times.partition_point(|&s| s <= t0);
        let b = self.times.partition_point(|&s| s < t1);
        for v in &self.speeds[a..b.max(a)] {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        (lo * 60.0, hi * 60.0)
    }
}

/// Half-width of the interpolation kernel, samples.
const TAPS: usize = 8;
/// Kernel table resolution, entries per sample.
const TABLE_RES: usize = 512;

/// A Lanczos (windowed-sinc) interpolation kernel, tabulated.
#[derive(Debug, Clone)]
pub struct Interpolator {
    table: Vec<f64>,
}

impl Default for Interpolator {
    fn default() -> Self {
        let a = TAPS as f64;
        let table = (0..=TAPS * TABLE_RES + 1)
            .map(|i| {
                let x = i as f64 / TABLE_RES as f64;
                if x == 0.0 {
                    1.0
                } else if x >= a {
                    0.0
                } else {
                    let px = std::f64::consts::PI * x;
                    a * px.sin() * (px / a).sin() / (px * px)
                }
            })
            .collect();
        Interpolator { table }
    }
}

impl Interpolator {
    fn kernel(&self, x: f64) -> f64 {
        let p = x.abs() * TABLE_RES as f64;
        let i = p as usize;
        if i >= TAPS * TABLE_RES {
            return 0.0;
        }
        let w = p - i as f64;
        self.table[i] + w * (self.table[i + 1] - self.table[i])
    }

    /// The signal's value at time `t` (NaN near a gap or outside it).
    pub fn at(&self, s: &Signal, t: f64) -> f64 {
        let x = (t - s.t0) * s.fs;
        let i = x.floor();
        if !(i >= TAPS as f64 && (i as usize) + TAPS < s.samples.len()) {
            return f64::NAN;
        }
        let i = i as usize;
        let frac = x - i as f64;
        let mut acc = 0.0;
        for k in 0..2 * TAPS {
            let j = i + k + 1 - TAPS;
            acc += s.samples[j] * self.kernel(frac - (k as f64 + 1.0 - TAPS as f64));
        }
        acc
    }
}

/// Checks that both signals resolve the top harmonic at the top speed.
pub fn check_sample_rates(
    signals: [&Signal; 2],
    settings: &OrderSettings,
    max_rpm: f64,
) -> Result<(), CompareError> {
    let top = settings.harmonics as f64 * f64::from(settings.teeth) * max_rpm / 60.0;
    for s in signals {
        if top >= 0.5 * s.fs {
            return Err(CompareError::SampleRate {
                stream: s.name.clone(),
                reason: format!(
                    "{:.0} Hz cannot resolve mesh harmonic {} at {:.0} Hz ({max_rpm:.0} rpm); needs more than {:.0} Hz, or fewer harmonics",
                    s.fs, settings.harmonics, top, 2.0 * top
                ),
            });
        }
    }
    Ok(())
}

struct Plan {
    fft: Arc<dyn Fft<f64>>,
    buf: Vec<Complex<f64>>,
}

/// Runs the order analysis of `measured` and `predicted` (already aligned
/// in time) over their common span, with the speed (rpm) and optional torque
/// (N·m) tracks.
pub fn analyse(
    measured: &Signal,
    predicted: &Signal,
    speed: &Track,
    torque: Option<&Track>,
    settings: &OrderSettings,
) -> Result<OrderAnalysis, CompareError> {
    let map = PhaseMap::new(speed)?;
    let start = measured.t0.max(predicted.t0);
    let end = measured.end().min(predicted.end());
    let rev_len = settings.revolutions as f64;
    let first = map.revs_at(start).ceil();
    let last = map.revs_at(end);
    let count = ((last - first) / rev_len).floor().max(0.0) as usize;
    let orders = settings.harmonics * settings.teeth as usize;
    let fs_max = measured.fs.max(predicted.fs);
    let interp = Interpolator::default();
    let mut planner = FftPlanner::new();
    let mut plans: std::collections::HashMap<usize, Plan> = std::collections::HashMap::new();
    let mut out = OrderAnalysis {
        windows: Vec::new(),
        skipped_unsteady: 0,
        skipped_gaps: 0,
    };
    let mut hint = 0;
    let mut times = Vec::new();
    for w in 0..count {
        let r0 = first + w as f64 * rev_len;
        let t0 = map.time_at(r0, &mut hint);
        let mut h_end = hint;
        let t1 = map.time_at(r0 + rev_len, &mut h_end);
        let (lo, hi) = map.speed_range(t0, t1);
        let mean_rpm = rev_len * 60.0 / (t1 - t0);
        if (hi - lo) / mean_rpm > settings.max_speed_variation {
            out.skipped_unsteady += 1;
            continue;
        }
        // Grid rate at the slowest speed at least the faster sample rate.
        let per_rev_min = fs_max * 60.0 / lo;
        let per_rev = (per_rev_min / f64::from(settings.teeth))
            .max(4.0 * settings.harmonics as f64)
            .ceil() as usize;
        let per_cycle = per_rev.next_power_of_two();
        let n = settings.revolutions * settings.teeth as usize * per_cycle;
        let plan = plans.entry(n).or_insert_with(|| Plan {
            fft: planner.plan_fft_forward(n),
            buf: vec![Complex::new(0.0, 0.0); n],
        });
        let mut h = hint;
        times.clear();
        times.extend((0..n).map(|j| map.time_at(r0 + rev_len * j as f64 / n as f64, &mut h)));
        let mut amps = [Vec::new(), Vec::new()];
        let mut gap = false;
        for (s, amp) in [measured, predicted].into_iter().zip(amps.iter_mut()) {
            for (c, &t) in plan.buf.iter_mut().zip(&times) {
                *c = Complex::new(interp.at(s, t), 0.0);
            }
            if plan.buf.iter().any(|c| !c.re.is_finite()) {
                gap = true;
                break;
            }
            plan.fft.process(&mut plan.buf);
            let scale = 2.0 / n as f64;
            *amp = (1..=orders)
                .map(|k| plan.buf[k * settings.revolutions].norm() * scale)
                .collect();
        }
        if gap {
            out.skipped_gaps += 1;
            continue;
        }
        let [m, p] = amps;
        out.windows.push(Window {
            start_s: t0,
            end_s: t1,
            speed_rpm: mean_rpm,
            torque_nm: torque.map_or(f64::NAN, |q| 0.5 * (q.at(t0) + q.at(t1))),
            measured: m,
            predicted: p,
        });
    }
    Ok(out)
}

//! The pinion speed from a tacho pulse train.

use super::signal::{Signal, Track};
use super::CompareError;

/// The pinion speed (rpm) from a tacho signal with `pulses_per_rev` pulses
/// per pinion revolution: rising crossings of the level half-way between the
/// signal's 1st and 99th percentile, timed by linear interpolation; the speed
/// of each interval between pulses is stamped at its middle.
pub fn tacho_speed(signal: &Signal, pulses_per_rev: f64) -> Result<Track, CompareError> {
    let mut finite: Vec<f64> = signal
        .samples
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    finite.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        finite
            .get(((finite.len().max(1) - 1) as f64 * q) as usize)
            .copied()
    };
    let (Some(lo), Some(hi)) = (pick(0.01), pick(0.99)) else {
        return Err(CompareError::Speed(format!(
            "{}: the tacho signal is empty",
            signal.name
        )));
    };
    let level = 0.5 * (lo + hi);
    let mut edges = Vec::new();
    for (i, w) in signal.samples.windows(2).enumerate() {
        if w[0] < level && w[1] >= level {
            let frac = (level - w[0]) / (w[1] - w[0]);
            edges.push(signal.t0 + (i as f64 + frac) / signal.fs);
        }
    }
    if edges.len() < 3 || hi <= lo {
        return Err(CompareError::Speed(format!(
            "{}: {} pulse(s) found (level {level:.3}); accepted a pulse train with at least 3 rising edges",
            signal.name,
            edges.len()
        )));
    }
    let (times, values) = edges
        .windows(2)
        .map(|e| (0.5 * (e[0] + e[1]), 60.0 / (pulses_per_rev * (e[1] - e[0]))))
        .unzip();
    Ok(Track {
        name: signal.name.clone(),
        times,
        values,
    })
}

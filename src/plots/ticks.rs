//! Tick positions and label placement (pure functions on numbers and pixels).

/// Tick positions over `[lo, hi]` at a "nice" step (1, 2, 2.5 or 5 × 10^k)
/// giving at most about `max` ticks; with `integer`, the step is a whole
/// number ≥ 1 (an axis of harmonic orders never gets 1.5). Returns the ticks
/// and the step.
pub(crate) fn nice_ticks(lo: f64, hi: f64, max: usize, integer: bool) -> (Vec<f64>, f64) {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return (Vec::new(), 1.0);
    }
    let raw = (hi - lo) / max.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let mut step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    if integer {
        step = step.max(1.0).round();
        if step == 3.0 {
            step = 2.0;
        }
    }
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last)
        .map(|k| k as f64 * step)
        .map(|v| if v.abs() < 1e-9 * step { 0.0 } else { v })
        .collect();
    (ticks, step)
}

/// Decimals that show a tick step without rounding it away (0.25 → 2).
pub(crate) fn decimals_for(step: f64) -> usize {
    (0..6)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(6)
}

/// Whether every value is a whole number (an axis of orders or teeth).
pub(crate) fn all_integer(values: impl IntoIterator<Item = f64>) -> bool {
    let mut any = false;
    for v in values {
        if v.is_finite() {
            if v.fract() != 0.0 {
                return false;
            }
            any = true;
        }
    }
    any
}

/// Greedy lanes for intervals `[a, b]` (pixels): each interval goes into the
/// first lane where it keeps `gap` from every interval already there. Returns
/// each interval's lane, in input order.
pub(crate) fn lanes(intervals: &[(f64, f64)], gap: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..intervals.len()).collect();
    order.sort_by(|&i, &j| intervals[i].0.total_cmp(&intervals[j].0));
    let mut taken: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut lane_of = vec![0; intervals.len()];
    for i in order {
        let (a, b) = intervals[i];
        let free = |lane: &Vec<(f64, f64)>| lane.iter().all(|&(c, d)| b + gap <= c || d + gap <= a);
        let lane = match taken.iter().position(free) {
            Some(l) => l,
            None => {
                taken.push(Vec::new());
                taken.len() - 1
            }
        };
        taken[lane].push((a, b));
        lane_of[i] = lane;
    }
    lane_of
}

/// Label centres (pixels, any order) moved apart to at least `gap` from each
/// other, as little as possible, and kept within `[lo, hi]` when they fit.
pub(crate) fn spread(centres: &[f64], gap: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by(|&i, &j| centres[i].total_cmp(&centres[j]));
    let mut placed: Vec<f64> = order.iter().map(|&i| centres[i].clamp(lo, hi)).collect();
    for k in 1..placed.len() {
        placed[k] = placed[k].max(placed[k - 1] + gap);
    }
    // Pushed past the bottom: shift back up, keeping the gaps.
    if let Some(&last) = placed.last() {
        if last > hi {
            let n = placed.len();
            placed[n - 1] = hi;
            for k in (0..n - 1).rev() {
                placed[k] = placed[k].min(placed[k + 1] - gap);
            }
        }
    }
    let mut out = vec![0.0; centres.len()];
    for (k, &i) in order.iter().enumerate() {
        out[i] = placed[k];
    }
    out
}

/// A linear f64 axis whose ticks (and grid lines) are exactly `ticks`.
pub(crate) struct Ticked {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ticked {
    pub(crate) fn new((lo, hi): (f64, f64), ticks: Vec<f64>) -> Self {
        Ticked { lo, hi, ticks }
    }
}

impl plotters::coord::ranged1d::Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.lo) / (self.hi - self.lo);
        let (a, b) = (f64::from(limit.0), f64::from(limit.1));
        (a + t * (b - a)).round() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_axes_get_whole_number_ticks() {
        let (t, step) = nice_ticks(0.5, 5.5, 10, true);
        assert_eq!(t, [1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(step, 1.0);
        let (t, _) = nice_ticks(0.5, 5.5, 10, false);
        assert!(t.contains(&1.5));
    }

    #[test]
    fn lanes_separate_overlapping_intervals() {
        let l = lanes(&[(0.0, 10.0), (5.0, 15.0), (20.0, 30.0), (8.0, 12.0)], 2.0);
        assert_eq!(l, [0, 1, 0, 2]);
    }

    #[test]
    fn spread_keeps_the_gap_and_the_bounds() {
        let s = spread(&[100.0, 101.0, 99.0, 300.0], 16.0, 0.0, 310.0);
        let mut v = s.clone();
        v.sort_by(f64::total_cmp);
        assert!(v.windows(2).all(|w| w[1] - w[0] >= 16.0 - 1e-9), "{s:?}");
        assert_eq!(s[3], 300.0);
        let s = spread(&[300.0, 305.0], 16.0, 0.0, 310.0);
        assert!(s.iter().all(|&y| y <= 310.0) && (s[1] - s[0]).abs() >= 16.0);
    }
}

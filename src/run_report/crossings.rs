//! The Campbell crossings a run passed: mesh harmonic n of a z-tooth pinion
//! excites f = n·z·rpm/60 (docs/model.md §1), which meets natural frequency
//! f_r (§7) at 60·f_r/(n·z) rpm; a crossing is passed when that speed lies in
//! the run's speed range.

use serde::Serialize;

use super::DrivePoint;

/// One resonance speed inside the run's speed range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// Mode number as `gearnoise modes` counts it (1 = the first listed).
    pub mode: usize,
    /// Natural frequency, Hz.
    pub natural_hz: f64,
    /// Mesh harmonic n.
    pub harmonic: usize,
    /// Pinion speed of the crossing, rpm.
    pub rpm: f64,
    /// When the drive first passed that speed, s since the bag's first
    /// message (None without ShaftState samples).
    pub first_passed_s: Option<f64>,
}

/// The crossings of harmonics 1..=`harmonics` (pinion of `teeth` teeth) with
/// the natural frequencies `naturals_hz` (mode r+1 at index r; values ≤ 0
/// and non-finite values are skipped) within `speed_range` (rpm), sorted by
/// speed; `drive` gives the first time each was passed.
pub fn crossings(
    naturals_hz: &[f64],
    harmonics: usize,
    teeth: u32,
    speed_range: (f64, f64),
    drive: &[DrivePoint],
) -> Vec<Crossing> {
    let (lo, hi) = speed_range;
    let z = f64::from(teeth.max(1));
    let mut out = Vec::new();
    for (r, &f) in naturals_hz.iter().enumerate() {
        if !(f.is_finite() && f > 0.0) {
            continue;
        }
        for n in 1..=harmonics {
            let rpm = 60.0 * f / (n as f64 * z);
            if (lo..=hi).contains(&rpm) {
                out.push(Crossing {
                    mode: r + 1,
                    natural_hz: f,
                    harmonic: n,
                    rpm,
                    first_passed_s: first_passed(drive, rpm),
                });
            }
        }
    }
    out.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    out
}

/// The first time the speed reaches `rpm` (linear between samples), s.
fn first_passed(drive: &[DrivePoint], rpm: f64) -> Option<f64> {
    let first = drive.first()?;
    if first.speed_rpm == rpm {
        return Some(first.time_s);
    }
    drive.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        let (lo, hi) = if a.speed_rpm <= b.speed_rpm {
            (a.speed_rpm, b.speed_rpm)
        } else {
            (b.speed_rpm, a.speed_rpm)
        };
        if !(lo..=hi).contains(&rpm) || hi == lo {
            return (hi == lo && hi == rpm).then_some(a.time_s);
        }
        let f = (rpm - a.speed_rpm) / (b.speed_rpm - a.speed_rpm);
        Some(a.time_s + f * (b.time_s - a.time_s))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> Vec<DrivePoint> {
        (0..=10)
            .map(|k| DrivePoint {
                time_s: 0.1 * k as f64,
                speed_rpm: 1000.0 + 400.0 * k as f64,
                torque_nm: 22.6,
            })
            .collect()
    }

    #[test]
    fn resonance_speeds_in_range_with_their_passing_time() {
        // 28 teeth: 1400 Hz is met by harmonic 1 at 3000 rpm, harmonic 2 at
        // 1500 rpm; harmonic 3 (1000 rpm) is at the range's edge, 4 below it.
        let c = crossings(&[0.0, 1400.0, f64::NAN], 4, 28, (1000.0, 5000.0), &ramp());
        let got: Vec<(usize, usize, f64)> = c.iter().map(|c| (c.mode, c.harmonic, c.rpm)).collect();
        assert_eq!(
            got,
            vec![(2, 3, 1000.0), (2, 2, 1500.0), (2, 1, 3000.0)],
            "{c:?}"
        );
        assert_eq!(c[0].first_passed_s, Some(0.0));
        assert!((c[1].first_passed_s.unwrap() - 0.125).abs() < 1e-12);
        assert!((c[2].first_passed_s.unwrap() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn nothing_outside_the_range_and_no_time_without_samples() {
        assert!(crossings(&[10.0], 3, 28, (1000.0, 5000.0), &ramp()).is_empty());
        let c = crossings(&[1400.0], 1, 28, (2000.0, 4000.0), &[]);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].first_passed_s, None);
    }
}

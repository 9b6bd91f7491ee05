//! The comparison report: per mesh harmonic and per operating segment
//! (speed × torque bins) the measured and predicted levels and their
//! difference, overall metrics, the averaged order spectra and the order
//! tracks; as a table, JSON (`docs/compare-json.md`) and CSV.
//!
//! Levels are rms levels re 1 µm/s² (ISO 1683) of a harmonic of single-sided
//! peak amplitude A (m/s²): L = 20 log10(A / √2 / 1e-6); over several windows
//! the amplitudes are averaged in energy, L = 10 log10(mean A² / 2 / 1e-12).
//! A difference is measured − predicted.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use serde::Serialize;

use super::align::Alignment;
use super::order::{OrderAnalysis, Window};
use super::CompareOptions;

/// Reference of the levels, m/s² rms (ISO 1683).
pub const REF_M_S2: f64 = 1e-6;

/// The rms level (dB re 1 µm/s²) of a harmonic of peak amplitude `a` m/s².
pub fn rms_level_db(a: f64) -> f64 {
    20.0 * (a / std::f64::consts::SQRT_2 / REF_M_S2).log10()
}

/// Widths of the operating-segment bins.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SegmentBins {
    /// Speed bin width, rpm (bins start at 0).
    pub speed_rpm: f64,
    /// Torque bin width, N·m (bins start at 0).
    pub torque_nm: f64,
}

impl Default for SegmentBins {
    fn default() -> Self {
        SegmentBins {
            speed_rpm: 500.0,
            torque_nm: 10.0,
        }
    }
}

/// The rms level (dB re 1 µm/s²) of the energy mean of peak amplitudes (m/s²).
pub fn level_db(amplitudes: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = amplitudes.fold((0.0, 0usize), |(s, n), a| (s + a * a, n + 1));
    if n == 0 {
        return f64::NAN;
    }
    10.0 * (sum / n as f64 / 2.0 / (REF_M_S2 * REF_M_S2)).log10()
}

/// Pearson correlation of two equally long series (NaN if degenerate).
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .collect();
    let n = pairs.len() as f64;
    if pairs.len() < 3 {
        return f64::NAN;
    }
    let (ma, mb) = pairs
        .iter()
        .fold((0.0, 0.0), |(s, t), (x, y)| (s + x / n, t + y / n));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in &pairs {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    if saa == 0.0 || sbb == 0.0 {
        return f64::NAN;
    }
    sab / (saa * sbb).sqrt()
}

/// Measured and predicted level of one harmonic, dB re 1 µm/s².
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Levels {
    /// Mesh harmonic n.
    pub order: usize,
    /// Measured level, dB re 1 µm/s².
    pub measured_db: f64,
    /// Predicted level, dB re 1 µm/s².
    pub predicted_db: f64,
    /// measured − predicted, dB.
    pub difference_db: f64,
}

impl Levels {
    fn of(order: usize, windows: &[&Window], teeth: u32) -> Levels {
        let m = level_db(windows.iter().map(|w| w.harmonic(order, teeth).0));
        let p = level_db(windows.iter().map(|w| w.harmonic(order, teeth).1));
        Levels {
            order,
            measured_db: m,
            predicted_db: p,
            difference_db: m - p,
        }
    }
}

/// One harmonic over the whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HarmonicSummary {
    /// Levels over every window.
    #[serde(flatten)]
    pub levels: Levels,
    /// Correlation of the measured and predicted order tracks (dB per window).
    pub track_correlation: f64,
    /// Speed of the window with the highest measured level, rpm.
    pub measured_peak_rpm: f64,
    /// Speed of the window with the highest predicted level, rpm.
    pub predicted_peak_rpm: f64,
}

/// One operating segment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// Speed bin [low, high), rpm.
    pub speed_rpm: [f64; 2],
    /// Torque bin [low, high), N·m (NaN without a torque stream).
    pub torque_nm: [f64; 2],
    /// Mean speed of its windows, rpm.
    pub mean_speed_rpm: f64,
    /// Mean torque of its windows, N·m.
    pub mean_torque_nm: f64,
    /// Windows in it.
    pub windows: usize,
    /// Levels per harmonic, order 1 first.
    pub harmonics: Vec<Levels>,
}

/// Overall agreement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Overall {
    /// RMS over segments × harmonics of the difference, dB.
    pub rms_db_error: f64,
    /// Mean of the same differences, dB (positive: measured louder).
    pub mean_db_error: f64,
    /// Correlation of the order tracks of all harmonics pooled.
    pub track_correlation: f64,
}

/// Order spectra averaged (energy) over every window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderSpectrum {
    /// Shaft orders 1..=harmonics·z_p.
    pub orders: Vec<usize>,
    /// Measured levels, dB re 1 µm/s².
    pub measured_db: Vec<f64>,
    /// Predicted levels, dB re 1 µm/s².
    pub predicted_db: Vec<f64>,
}

/// One window's mesh-harmonic levels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackPoint {
    /// Window start, s (predicted clock).
    pub time_s: f64,
    /// Mean speed, rpm.
    pub speed_rpm: f64,
    /// Mean torque, N·m.
    pub torque_nm: f64,
    /// Measured level per harmonic, dB re 1 µm/s².
    pub measured_db: Vec<f64>,
    /// Predicted level per harmonic, dB re 1 µm/s².
    pub predicted_db: Vec<f64>,
}

/// The whole report; its JSON form is documented in `docs/compare-json.md`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareReport {
    /// The bag.
    pub input: PathBuf,
    /// `TOPIC:FIELD` of the measured and the predicted stream.
    pub measured: String,
    pub predicted: String,
    /// `TOPIC:FIELD` of the speed and the torque ("" if none).
    pub speed: String,
    pub torque: String,
    /// Sample rates, Hz.
    pub measured_sample_rate_hz: f64,
    pub predicted_sample_rate_hz: f64,
    /// Pinion teeth, window length (revolutions), harmonics.
    pub teeth: u32,
    pub revolutions: usize,
    pub harmonic_count: usize,
    pub max_speed_variation: f64,
    pub bins: SegmentBins,
    /// The offset removed before comparing.
    pub alignment: AlignmentJson,
    /// Windows analysed and skipped.
    pub windows: usize,
    pub skipped_unsteady: usize,
    pub skipped_gaps: usize,
    pub harmonics: Vec<HarmonicSummary>,
    pub segments: Vec<Segment>,
    pub overall: Overall,
    pub order_spectrum: OrderSpectrum,
    pub tracks: Vec<TrackPoint>,
    /// Bad input found in the two streams, one line each (printed on
    /// stderr; not part of the JSON).
    #[serde(skip)]
    pub warnings: Vec<String>,
}

/// [`Alignment`] as reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AlignmentJson {
    /// Measured later than predicted by, s.
    pub delay_s: f64,
    /// The same in predicted samples.
    pub delay_samples: f64,
    /// Normalised correlation at the peak (NaN → null when not estimated).
    pub correlation: f64,
}

fn bin(v: f64, width: f64) -> i64 {
    if v.is_finite() {
        (v / width).floor() as i64
    } else {
        i64::MIN
    }
}

impl CompareReport {
    /// Builds the report from an analysis (with at least one window).
    pub fn new(
        input: PathBuf,
        names: [&str; 2],
        drive: [&str; 2],
        rates: [f64; 2],
        alignment: Alignment,
        analysis: &OrderAnalysis,
        options: &CompareOptions,
    ) -> CompareReport {
        let z = options.order.teeth;
        let h = options.order.harmonics;
        let bins = options.bins;
        let all: Vec<&Window> = analysis.windows.iter().collect();
        let db = rms_level_db;
        let tracks: Vec<TrackPoint> = all
            .iter()
            .map(|w| TrackPoint {
                time_s: w.start_s,
                speed_rpm: w.speed_rpm,
                torque_nm: w.torque_nm,
                measured_db: (1..=h).map(|n| db(w.harmonic(n, z).0)).collect(),
                predicted_db: (1..=h).map(|n| db(w.harmonic(n, z).1)).collect(),
            })
            .collect();
        let column = |n: usize, measured: bool| -> Vec<f64> {
            tracks
                .iter()
                .map(|t| {
                    if measured {
                        t.measured_db[n]
                    } else {
                        t.predicted_db[n]
                    }
                })
                .collect()
        };
        let peak_rpm = |v: &[f64]| {
            v.iter()
                .zip(&tracks)
                .filter(|(x, _)| x.is_finite())
                .max_by(|a, b| a.0.total_cmp(b.0))
                .map_or(f64::NAN, |(_, t)| t.speed_rpm)
        };
        let harmonics = (1..=h)
            .map(|n| {
                let (m, p) = (column(n - 1, true), column(n - 1, false));
                HarmonicSummary {
                    levels: Levels::of(n, &all, z),
                    track_correlation: correlation(&m, &p),
                    measured_peak_rpm: peak_rpm(&m),
                    predicted_peak_rpm: peak_rpm(&p),
                }
            })
            .collect();
        let mut groups: BTreeMap<(i64, i64), Vec<&Window>> = BTreeMap::new();
        for w in &all {
            let key = (
                bin(w.speed_rpm, bins.speed_rpm),
                bin(w.torque_nm, bins.torque_nm),
            );
            groups.entry(key).or_default().push(w);
        }
        let segments: Vec<Segment> = groups
            .into_iter()
            .map(|((s, q), ws)| {
                let n = ws.len() as f64;
                let edges = |k: i64, width: f64| {
                    if k == i64::MIN {
                        [f64::NAN; 2]
                    } else {
                        [k as f64 * width, (k + 1) as f64 * width]
                    }
                };
                Segment {
                    speed_rpm: edges(s, bins.speed_rpm),
                    torque_nm: edges(q, bins.torque_nm),
                    mean_speed_rpm: ws.iter().map(|w| w.speed_rpm).sum::<f64>() / n,
                    mean_torque_nm: ws.iter().map(|w| w.torque_nm).sum::<f64>() / n,
                    windows: ws.len(),
                    harmonics: (1..=h).map(|k| Levels::of(k, &ws, z)).collect(),
                }
            })
            .collect();
        let diffs: Vec<f64> = segments
            .iter()
            .flat_map(|s| s.harmonics.iter().map(|l| l.difference_db))
            .filter(|d| d.is_finite())
            .collect();
        // No finite difference (e.g. a prediction of zero pressure, −inf dB, at
        // zero torque): the errors are undefined (NaN, JSON null), not 0 dB.
        let nd = if diffs.is_empty() {
            f64::NAN
        } else {
            diffs.len() as f64
        };
        let pooled_m: Vec<f64> = (0..h).flat_map(|n| column(n, true)).collect();
        let pooled_p: Vec<f64> = (0..h).flat_map(|n| column(n, false)).collect();
        let overall = Overall {
            rms_db_error: (diffs.iter().map(|d| d * d).sum::<f64>() / nd).sqrt(),
            mean_db_error: diffs.iter().sum::<f64>() / nd,
            track_correlation: correlation(&pooled_m, &pooled_p),
        };
        let orders = h * z as usize;
        let order_spectrum = OrderSpectrum {
            orders: (1..=orders).collect(),
            measured_db: (0..orders)
                .map(|k| level_db(all.iter().map(|w| w.measured[k])))
                .collect(),
            predicted_db: (0..orders)
                .map(|k| level_db(all.iter().map(|w| w.predicted[k])))
                .collect(),
        };
        CompareReport {
            input,
            measured: names[0].to_owned(),
            predicted: names[1].to_owned(),
            speed: drive[0].to_owned(),
            torque: drive[1].to_owned(),
            measured_sample_rate_hz: rates[0],
            predicted_sample_rate_hz: rates[1],
            teeth: z,
            revolutions: options.order.revolutions,
            harmonic_count: h,
            max_speed_variation: options.order.max_speed_variation,
            bins,
            alignment: AlignmentJson {
                delay_s: alignment.delay_s,
                delay_samples: alignment.delay_samples,
                correlation: alignment.correlation,
            },
            windows: analysis.windows.len(),
            skipped_unsteady: analysis.skipped_unsteady,
            skipped_gaps: analysis.skipped_gaps,
            harmonics,
            segments,
            overall,
            order_spectrum,
            tracks,
            warnings: Vec::new(),
        }
    }

    /// The report as JSON (non-finite numbers become null).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// One CSV row per segment and harmonic, with a header line.
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "speed_low_rpm,speed_high_rpm,torque_low_nm,torque_high_nm,mean_speed_rpm,mean_torque_nm,windows,harmonic,measured_db,predicted_db,difference_db\n",
        );
        for s in &self.segments {
            for l in &s.harmonics {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{:.3},{:.3},{},{},{:.4},{:.4},{:.4}",
                    s.speed_rpm[0],
                    s.speed_rpm[1],
                    s.torque_nm[0],
                    s.torque_nm[1],
                    s.mean_speed_rpm,
                    s.mean_torque_nm,
                    s.windows,
                    l.order,
                    l.measured_db,
                    l.predicted_db,
                    l.difference_db
                );
            }
        }
        out
    }

    /// The human-readable table.
    pub fn to_table(&self) -> String {
        let mut out = String::new();
        let a = &self.alignment;
        let _ = writeln!(
            out,
            "measured  {} ({} Hz)",
            self.measured, self.measured_sample_rate_hz
        );
        let _ = writeln!(
            out,
            "predicted {} ({} Hz)",
            self.predicted, self.predicted_sample_rate_hz
        );
        let correlation = match a.correlation.is_nan() {
            true => "not estimated: --max-delay 0".to_string(),
            false => format!("correlation {:.3}", a.correlation),
        };
        let _ = writeln!(
            out,
            "delay {:.6} s ({:.2} samples at the predicted {} Hz, {correlation}); {} windows of {} revolutions ({} unsteady, {} with gaps skipped)",
            a.delay_s, a.delay_samples, self.predicted_sample_rate_hz, self.windows, self.revolutions,
            self.skipped_unsteady, self.skipped_gaps
        );
        let _ = writeln!(
            out,
            "levels: rms, dB re 1 µm/s² (ISO 1683); diff = measured − predicted"
        );
        let _ = writeln!(
            out,
            "\nharmonic  measured  predicted   diff  track-corr  peak-rpm meas/pred"
        );
        for h in &self.harmonics {
            let l = &h.levels;
            let _ = writeln!(
                out,
                "{:>8}  {:>8}  {:>9}  {:>5}  {:>10}  {:>8}/{}",
                l.order,
                cell(l.measured_db, 2, false),
                cell(l.predicted_db, 2, false),
                cell(l.difference_db, 2, true),
                cell(h.track_correlation, 3, false),
                cell(h.measured_peak_rpm, 0, false),
                cell(h.predicted_peak_rpm, 0, false)
            );
        }
        let _ = writeln!(
            out,
            "\nspeed (rpm)   torque (N·m)  windows  harmonic  measured  predicted   diff"
        );
        for s in &self.segments {
            for l in &s.harmonics {
                let _ = writeln!(
                    out,
                    "{:>5.0}–{:<5.0}  {:>5}–{:<5}  {:>7}  {:>8}  {:>8}  {:>9}  {:>5}",
                    s.speed_rpm[0],
                    s.speed_rpm[1],
                    cell(s.torque_nm[0], 1, false),
                    cell(s.torque_nm[1], 1, false),
                    s.windows,
                    l.order,
                    cell(l.measured_db, 2, false),
                    cell(l.predicted_db, 2, false),
                    cell(l.difference_db, 2, true)
                );
            }
        }
        let o = &self.overall;
        let _ = writeln!(
            out,
            "\noverall: RMS dB error {} dB, mean {} dB, track correlation {}",
            cell(o.rms_db_error, 2, false),
            cell(o.mean_db_error, 2, true),
            cell(o.track_correlation, 3, false)
        );
        out
    }
}

/// A number of the table with `digits` decimals (`+` sign when `signed`);
/// `n/a` for NaN, a value that is undefined (a correlation of fewer than two
/// windows, a level difference without a finite level, no torque stream).
fn cell(v: f64, digits: usize, signed: bool) -> String {
    match (v.is_nan(), signed) {
        (true, _) => "n/a".into(),
        (false, true) => format!("{v:+.digits$}"),
        (false, false) => format!("{v:.digits$}"),
    }
}

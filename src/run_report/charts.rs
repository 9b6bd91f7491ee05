//! The page's charts, drawn by [`crate::plots`] (and the comparison's by
//! [`crate::plots::compare`]) into a private temporary folder and inlined as
//! `<svg>` elements: the page then needs no file beside it.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use super::{DrivePoint, RunReport, MAX_CHART_POINTS};
use crate::error::{Error, Result};
use crate::messages::HarmonicSpl;
use crate::plots::{campbell, fmt_number, line_chart_marked, Marker, Series};

/// A temporary folder for the drawn files, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Scratch> {
        static COUNTER: AtomicU32 = AtomicU32::new(0);
        let dir = std::env::temp_dir().join(format!(
            "gearnoise-report-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir)
            .map_err(|e| Error::file("report charts", dir.display().to_string(), e))?;
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// One chart for the page.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Which section shows it: `history`, `levels`, `campbell` or `comparison`.
    pub section: &'static str,
    /// The `<svg>` element.
    pub svg: String,
}

/// The `<svg>` element of a drawn SVG file: without the XML prolog, and
/// without the namespace attribute (implied inside HTML), so that the page
/// holds no URL at all.
fn inline(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::file("report charts", path.display().to_string(), e))?;
    let start = text.find("<svg").unwrap_or(0);
    Ok(text[start..]
        .replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
        .trim_end()
        .to_string())
}

/// The SVG among the files a chart function wrote.
fn svg_of(paths: &[PathBuf]) -> Result<String> {
    let svg = paths
        .iter()
        .find(|p| p.extension().is_some_and(|e| e == "svg"))
        .ok_or_else(|| Error::Unsupported("report: a chart wrote no SVG file".into()))?;
    inline(svg)
}

/// At most [`MAX_CHART_POINTS`] of `points`, evenly spaced, first and last kept.
pub fn thin(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= MAX_CHART_POINTS {
        return points;
    }
    let step = (n - 1) as f64 / (MAX_CHART_POINTS - 1) as f64;
    (0..MAX_CHART_POINTS)
        .map(|k| points[((k as f64 * step).round() as usize).min(n - 1)])
        .collect()
}

/// The drive samples at which the torque changed (by more than 1e-9 N·m),
/// labelled with the new torque.
pub fn torque_steps(drive: &[DrivePoint]) -> Vec<DrivePoint> {
    drive
        .windows(2)
        .filter(|w| (w[1].torque_nm - w[0].torque_nm).abs() > 1e-9)
        .map(|w| w[1])
        .collect()
}

/// The run's events as markers on a time axis (`at_rpm` false) or a speed
/// axis: torque steps and surface-profile changes (at the drive's speed then).
fn events(report: &RunReport, at_rpm: bool) -> Vec<Marker> {
    let run = &report.run;
    let speed_at = |t: f64| {
        run.drive
            .iter()
            .rev()
            .find(|d| d.time_s <= t)
            .or(run.drive.first())
            .map(|d| d.speed_rpm)
    };
    let mut out: Vec<Marker> = torque_steps(&run.drive)
        .into_iter()
        .take(20)
        .map(|d| Marker {
            x: if at_rpm { d.speed_rpm } else { d.time_s },
            label: format!("{} N·m", fmt_number(d.torque_nm, 3)),
        })
        .collect();
    for p in run.profiles.iter().take(20) {
        let x = if at_rpm {
            speed_at(p.time_s)
        } else {
            Some(p.time_s)
        };
        if let Some(x) = x {
            out.push(Marker {
                x,
                label: format!("{} surface", p.gear),
            });
        }
    }
    out.sort_by(|a, b| a.x.total_cmp(&b.x));
    out
}

/// Level points of harmonic index `i` against speed: L_px (`x`) or L_py.
fn level_points(levels: &[HarmonicSpl], i: usize, x: bool) -> Vec<(f64, f64)> {
    levels
        .iter()
        .filter_map(|r| {
            let h = r.harmonics.get(i)?;
            Some((r.speed_rpm, if x { h.spl_px_db } else { h.spl_py_db }))
        })
        .collect()
}

/// Every chart of the page.
pub fn charts(report: &RunReport) -> Result<Vec<Chart>> {
    let scratch = Scratch::new()?;
    let dir = &scratch.0;
    let mut out = Vec::new();
    let run = &report.run;
    let push = |out: &mut Vec<Chart>, section, paths: Vec<PathBuf>| -> Result<()> {
        out.push(Chart {
            section,
            svg: svg_of(&paths)?,
        });
        Ok(())
    };
    if !run.drive.is_empty() {
        let pick =
            |f: fn(&DrivePoint) -> f64| thin(run.drive.iter().map(|d| (d.time_s, f(d))).collect());
        let time_events = events(report, false);
        for (stem, title, y, f) in [
            (
                "speed",
                "Pinion speed",
                "pinion speed [rpm]",
                (|d: &DrivePoint| d.speed_rpm) as fn(&DrivePoint) -> f64,
            ),
            ("torque", "Pinion torque", "pinion torque [N·m]", |d| {
                d.torque_nm
            }),
        ] {
            let paths = line_chart_marked(
                dir.join(stem),
                title,
                "time since the first message [s]",
                y,
                &[Series::new(stem, pick(f))],
                &time_events,
            )?;
            push(&mut out, "history", paths)?;
        }
    }
    let harmonics = report.levels.first().map_or(0, |r| r.harmonics.len());
    if harmonics > 0 {
        let rpm_events = events(report, true);
        for (x, name) in [(true, "L_px"), (false, "L_py")] {
            let series: Vec<Series> = (0..harmonics.min(10))
                .map(|i| {
                    Series::new(
                        format!("harmonic {}", i + 1),
                        thin(level_points(&report.levels, i, x)),
                    )
                })
                .collect();
            let paths = line_chart_marked(
                dir.join(format!("levels_{name}")),
                &format!("{name} per mesh harmonic"),
                "pinion speed [rpm]",
                "SPL [dB re 20 µPa]",
                &series,
                &rpm_events,
            )?;
            push(&mut out, "levels", paths)?;
        }
    }
    if let Some((lo, hi)) = run.speed_range(&report.levels).filter(|(lo, hi)| hi > lo) {
        let typed = report.params.typed();
        let (teeth, n) = (typed.gear.pinion.teeth, typed.analysis.harmonics as usize);
        let paths = campbell(
            dir.join("campbell"),
            &format!(
                "Campbell diagram over the run's speeds ({} natural frequencies)",
                report.naturals_model
            ),
            (lo.max(0.0), hi),
            n.clamp(1, 10),
            teeth,
            &report.naturals_hz,
        )?;
        push(&mut out, "campbell", paths)?;
    }
    comparison_charts(report, dir, &mut out)?;
    Ok(out)
}

/// The comparison's order tracks and difference map (engine), or the
/// recorded differences against speed.
fn comparison_charts(report: &RunReport, dir: &Path, out: &mut Vec<Chart>) -> Result<()> {
    match &report.comparison {
        super::Comparison::Engine { report: r, .. } => {
            let paths = crate::plots::compare::write_plots(r, &dir.join("compare"))?;
            for stem in ["order_tracks", "difference_map"] {
                if let Some(p) = paths.iter().find(|p| {
                    p.file_name()
                        .is_some_and(|n| n == format!("{stem}.svg").as_str())
                }) {
                    out.push(Chart {
                        section: "comparison",
                        svg: inline(p)?,
                    });
                }
            }
        }
        super::Comparison::Recorded { windows, .. } => {
            let n = windows.iter().map(|w| w.order.len()).max().unwrap_or(0);
            let series: Vec<Series> = (0..n.min(10))
                .map(|i| {
                    let points = windows
                        .iter()
                        .filter_map(|w| Some((w.speed_rpm, *w.difference_db.get(i)?)))
                        .collect();
                    Series::new(format!("harmonic {}", i + 1), thin(points))
                })
                .collect();
            let paths = line_chart_marked(
                dir.join("recorded_comparison"),
                "Measured − predicted, recorded live",
                "pinion speed [rpm]",
                "difference [dB]",
                &series,
                &[],
            )?;
            out.push(Chart {
                section: "comparison",
                svg: svg_of(&paths)?,
            });
        }
        super::Comparison::None { .. } => {}
    }
    Ok(())
}

//! The comparison's charts (SVG and PNG each): overlaid order spectra, order
//! tracks vs rpm for both streams, and the dB-difference map rpm × harmonic.

use std::path::{Path, PathBuf};

use super::report::CompareReport;
use crate::error::{Error, Result};
use crate::plots::{heat_map, line_chart, Series};

/// Writes `order_spectrum`, `order_tracks` and `difference_map` (`.svg` and
/// `.png`) into `dir` (created if missing); returns the paths written.
pub fn write_plots(report: &CompareReport, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file("--plots", dir.display().to_string(), e))?;
    let mut out = Vec::new();
    let s = &report.order_spectrum;
    let spectrum = |levels: &[f64]| {
        s.orders
            .iter()
            .zip(levels)
            .map(|(&o, &l)| (o as f64, l))
            .collect()
    };
    out.extend(line_chart(
        dir.join("order_spectrum"),
        "Order spectrum, averaged over the run",
        "pinion shaft order",
        "rms level (dB re 1 µm/s²)",
        &[
            Series::new("measured", spectrum(&s.measured_db)),
            Series::new("predicted", spectrum(&s.predicted_db)),
        ],
    )?);
    let mut tracks = Vec::new();
    for n in 0..report.harmonic_count {
        for (label, measured) in [("measured", true), ("predicted", false)] {
            let mut points: Vec<(f64, f64)> = report
                .tracks
                .iter()
                .map(|t| {
                    let l = if measured {
                        t.measured_db[n]
                    } else {
                        t.predicted_db[n]
                    };
                    (t.speed_rpm, l)
                })
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            tracks.push(Series::new(format!("H{} {label}", n + 1), points));
        }
    }
    out.extend(line_chart(
        dir.join("order_tracks"),
        "Mesh-harmonic order tracks",
        "pinion speed (rpm)",
        "rms level (dB re 1 µm/s²)",
        &tracks,
    )?);
    let cells: Vec<(f64, f64, f64)> = report
        .segments
        .iter()
        .flat_map(|seg| {
            seg.harmonics
                .iter()
                .map(move |l| (seg.mean_speed_rpm, l.order as f64, l.difference_db))
        })
        .collect();
    out.extend(heat_map(
        dir.join("difference_map"),
        "Measured − predicted",
        "pinion speed (rpm)",
        "mesh harmonic",
        &cells,
        "difference (dB)",
    )?);
    Ok(out)
}

//! The comparison's charts (SVG and PNG each): overlaid order spectra, order
//! tracks vs rpm for both streams, and the dB-difference map rpm × harmonic.

use std::path::{Path, PathBuf};

use super::{heat_map_cells, Cell, ColourScale, LineChart, Series, Style};
use crate::compare::CompareReport;
use crate::config::registry::axis_label;
use crate::error::{Error, Result};

/// The y label of every level chart: what the levels are (report.rs).
const LEVEL_LABEL: &str = "acceleration level, rms [dB re 1 µm/s²]";

/// Writes `order_spectrum`, `order_tracks` and `difference_map` (`.svg` and
/// `.png`) into `dir` (created if missing); returns the paths written.
pub fn write_plots(report: &CompareReport, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file("--plots", dir.display().to_string(), e))?;
    let speed = axis_label("operating.speed_rpm");
    let mut out = Vec::new();
    let s = &report.order_spectrum;
    let spectrum = |levels: &[f64]| {
        s.orders
            .iter()
            .zip(levels)
            .map(|(&o, &l)| (o as f64, l))
            .collect()
    };
    // Ticks at the mesh orders n·z_p; room on the right for the last one.
    let z = f64::from(report.teeth.max(1));
    let mesh_orders = (0..=report.harmonic_count).map(|n| n as f64 * z).collect();
    out.extend(
        LineChart::new(
            "Order spectrum, averaged over the run",
            "pinion shaft order",
            LEVEL_LABEL,
        )
        .line(
            Series::new("measured", spectrum(&s.measured_db)),
            Style::solid(0).width(4).opacity(0.5),
        )
        .line(
            Series::new("predicted", spectrum(&s.predicted_db)),
            Style::solid(1),
        )
        .x_ticks(mesh_orders)
        .x_padding(0.04)
        .render(dir.join("order_spectrum"))?,
    );
    // Each harmonic one hue: measured a wide pale solid line, predicted a
    // narrow dashed line on top, so that both show where they agree.
    let mut tracks = LineChart::new("Mesh-harmonic order tracks", &speed, LEVEL_LABEL);
    let track = |n: usize, measured: bool| -> Vec<(f64, f64)> {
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
        points
    };
    for n in 0..report.harmonic_count {
        tracks = tracks.line(
            Series::new(format!("H{} measured", n + 1), track(n, true)),
            Style::solid(n).width(4).opacity(0.45),
        );
        tracks = tracks.line(
            Series::new(format!("H{} predicted", n + 1), track(n, false)),
            Style::dashed(n).width(2),
        );
    }
    out.extend(tracks.render(dir.join("order_tracks"))?);
    out.extend(heat_map_cells(
        dir.join("difference_map"),
        "Measured − predicted per speed bin and mesh harmonic",
        &speed,
        "mesh harmonic n",
        &difference_cells(report),
        "measured − predicted [dB]",
        ColourScale::Diverging,
    )?);
    Ok(out)
}

/// The difference map's cells: the reported speed bins × harmonic n ± ½; where
/// a speed bin holds several torque bins, each gets an equal horizontal slice
/// of the harmonic's row (lowest torque at the bottom).
fn difference_cells(report: &CompareReport) -> Vec<Cell> {
    let mut cells = Vec::new();
    for seg in &report.segments {
        let same_speed: Vec<f64> = report
            .segments
            .iter()
            .filter(|o| o.speed_rpm == seg.speed_rpm)
            .map(|o| o.torque_nm[0])
            .collect();
        let k = same_speed
            .iter()
            .filter(|t| t.total_cmp(&seg.torque_nm[0]).is_lt())
            .count();
        let share = 1.0 / same_speed.len().max(1) as f64;
        for l in &seg.harmonics {
            let bottom = l.order as f64 - 0.5 + k as f64 * share;
            cells.push(Cell {
                x: seg.speed_rpm,
                y: [bottom, bottom + share],
                value: l.difference_db,
            });
        }
    }
    cells
}

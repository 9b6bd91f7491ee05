//! Line charts: plain x–y lines, rpm waterfalls of spectra and Campbell diagrams.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    axis_range, finite_range, fmt_number, is_finite_point, palette, render, segments, tick,
    DrawResult, Figure, Marker, RpmSpectrum, Series, FONT, LABEL_PX, TICK_PX, TITLE_PX,
};
use crate::error::{Error, Result};

/// A chart of polylines (shared by [`line_chart`], [`waterfall`], [`campbell`]).
struct Lines<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    x_range: (f64, f64),
    y_range: (f64, f64),
    /// Legend entries and lines, each drawn broken at non-finite points.
    lines: Vec<Line>,
    /// Free text in data coordinates (left-centre anchored).
    notes: Vec<(String, (f64, f64), RGBColor)>,
    /// Small circles in data coordinates.
    marks: Vec<((f64, f64), RGBColor)>,
    legend: bool,
}

struct Line {
    name: Option<String>,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
    dashed: bool,
}

impl Figure for Lines<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, (FONT, TITLE_PX))
            .margin(16)
            .margin_right(30)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(
                self.x_range.0..self.x_range.1,
                self.y_range.0..self.y_range.1,
            )?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for line in &self.lines {
            let style = line.color.stroke_width(line.width);
            // An all-non-finite line still gets its legend entry.
            let mut segs = segments(&line.points);
            if segs.is_empty() {
                segs.push(Vec::new());
            }
            let mut first = true;
            for seg in &segs {
                let anno = if line.dashed {
                    chart.draw_series(DashedLineSeries::new(seg.iter().copied(), 8, 5, style))?
                } else {
                    chart.draw_series(LineSeries::new(seg.iter().copied(), style))?
                };
                if let (true, Some(name)) = (first, &line.name) {
                    let c = line.color;
                    let w = line.width;
                    anno.label(name.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(w))
                    });
                }
                first = false;
                if seg.len() == 1 {
                    chart.draw_series(std::iter::once(Circle::new(seg[0], 3, style.filled())))?;
                }
            }
        }
        chart.draw_series(
            self.marks
                .iter()
                .map(|&(p, c)| Circle::new(p, 5, c.stroke_width(2))),
        )?;
        let note_style =
            TextStyle::from((FONT, TICK_PX).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        chart.draw_series(
            self.notes
                .iter()
                .map(|(text, p, c)| Text::new(text.clone(), *p, note_style.clone().color(c))),
        )?;
        if self.legend && self.lines.iter().any(|l| l.name.is_some()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, TICK_PX))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()?;
        }
        Ok(())
    }
}

/// `y` (lo, hi) raised at the top so that a legend of `entries` rows in the
/// upper right corner sits above every line instead of over them (a legend
/// row is about TICK_PX + 6 px of the ~520 px tall plotting area).
fn with_legend_room((lo, hi): (f64, f64), entries: usize) -> (f64, f64) {
    let legend_px = (entries as f64) * f64::from(TICK_PX + 6) + 20.0;
    let plot_px = f64::from(super::SIZE.1) - 2.0 * 16.0 - f64::from(TITLE_PX) - 50.0 - 10.0;
    let share = (legend_px / plot_px).min(0.5);
    (lo, hi + (hi - lo) * share / (1.0 - share))
}

/// A line chart of `series` with a legend, written as `<path_stem>.svg` and
/// `<path_stem>.png`; returns both paths. Axis ranges cover the finite points
/// (y padded by 5 %); non-finite points are skipped and break the line.
/// Units belong in the labels, e.g. `"frequency (Hz)"`, `"L_px (dB re 20 µPa)"`.
pub fn line_chart(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<Vec<PathBuf>> {
    line_chart_marked(path_stem, title, x_label, y_label, series, &[])
}

/// [`line_chart`] with labelled events: a dashed grey vertical line at each
/// marker's x (within the data's x range), its label at the top (e.g. a
/// torque step or a surface change in a run-up).
pub fn line_chart_marked(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    markers: &[Marker],
) -> Result<Vec<PathBuf>> {
    let finite = || {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| is_finite_point(p))
    };
    let x_range = axis_range(finite_range(finite().map(|p| p.0)), 0.0);
    let (y_lo, y_hi) = axis_range(finite_range(finite().map(|p| p.1)), 0.05);
    let y_range = with_legend_room((y_lo, y_hi), series.len());
    let grey = RGBColor(120, 120, 120);
    let shown = || {
        markers
            .iter()
            .filter(move |m| m.x.is_finite() && (x_range.0..=x_range.1).contains(&m.x))
    };
    let mut lines: Vec<Line> = series
        .iter()
        .enumerate()
        .map(|(i, s)| Line {
            name: Some(s.name.clone()),
            points: s.points.clone(),
            color: palette(i),
            width: 2,
            dashed: false,
        })
        .collect();
    lines.extend(shown().map(|m| Line {
        name: None,
        points: vec![(m.x, y_range.0), (m.x, y_hi)],
        color: grey,
        width: 1,
        dashed: true,
    }));
    // Labels just above the data, staggered so that neighbours do not overlap.
    let step = (y_range.1 - y_hi) / 4.0;
    let notes = shown()
        .enumerate()
        .map(|(k, m)| {
            let y = y_hi + step * (0.5 + (k % 2) as f64);
            (m.label.clone(), (m.x, y), grey)
        })
        .collect();
    let fig = Lines {
        title,
        x_label,
        y_label,
        x_range,
        y_range,
        lines,
        notes,
        marks: Vec::new(),
        legend: true,
    };
    render(path_stem.as_ref(), &fig)
}

/// Spectra stacked by speed: the spectra are sorted by rpm and the k-th
/// (from 0, slowest first) is drawn shifted up by k·`offset_per_step` (in
/// the units of the levels, e.g. 20 dB), labelled with its rpm at its right
/// end. `x_label` names frequency (Hz) or harmonic order; `y_label` the level
/// (e.g. "SPL (dB re 20 µPa)"); the offset is appended to it. docs/model.md §9.
pub fn waterfall(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    spectra: &[RpmSpectrum],
    offset_per_step: f64,
) -> Result<Vec<PathBuf>> {
    if !offset_per_step.is_finite() || offset_per_step < 0.0 {
        return Err(Error::invalid(
            "offset_per_step",
            crate::error::compact(offset_per_step),
            "a finite offset >= 0 (level units per rpm step)",
        ));
    }
    let mut sorted: Vec<&RpmSpectrum> = spectra.iter().collect();
    sorted.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    let shifted: Vec<Vec<(f64, f64)>> = sorted
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let dy = k as f64 * offset_per_step;
            s.points.iter().map(|&(x, y)| (x, y + dy)).collect()
        })
        .collect();
    let finite = || shifted.iter().flatten().filter(|p| is_finite_point(p));
    let (x0, x1) = axis_range(finite_range(finite().map(|p| p.0)), 0.0);
    // Room on the right for the rpm labels.
    let x_range = (x0, x1 + 0.14 * (x1 - x0));
    let y_range = axis_range(finite_range(finite().map(|p| p.1)), 0.06);
    let mut notes = Vec::new();
    let mut lines = Vec::new();
    for (k, (s, pts)) in sorted.iter().zip(&shifted).enumerate() {
        let color = palette(k);
        if let Some(&(x, y)) = pts.iter().rev().find(|p| is_finite_point(p)) {
            let label = format!("{} rpm", fmt_number(s.rpm, 1));
            notes.push((label, (x + 0.01 * (x1 - x0), y), color));
        }
        lines.push(Line {
            name: None,
            points: pts.clone(),
            color,
            width: 2,
            dashed: false,
        });
    }
    let marks = shifted
        .iter()
        .enumerate()
        .flat_map(|(k, pts)| {
            // Markers only where points are sparse (harmonic orders).
            let sparse = pts.len() <= 40;
            pts.iter()
                .filter(move |p| sparse && is_finite_point(p))
                .map(move |&p| (p, palette(k)))
        })
        .collect();
    let y_label = format!(
        "{y_label}, +{} per rpm step",
        fmt_number(offset_per_step, 3)
    );
    let fig = Lines {
        title,
        x_label,
        y_label: &y_label,
        x_range,
        y_range,
        lines,
        notes,
        marks,
        legend: false,
    };
    render(path_stem.as_ref(), &fig)
}

/// A Campbell diagram: the mesh-harmonic lines f = n·z·rpm/60 (Hz, n = 1..=
/// `mesh_harmonics`, z = `teeth` of the pinion, docs/model.md §1) over `rpm_range`
/// (rpm, lo < hi), with horizontal dashed lines at the natural frequencies (Hz,
/// docs/model.md §7; values ≤ 0 such as the rigid-body mode, and non-finite values,
/// are left out) and circles where a harmonic crosses one (a resonance speed
/// 60·f_r/(n·z) rpm).
pub fn campbell(
    path_stem: impl AsRef<Path>,
    title: &str,
    rpm_range: (f64, f64),
    mesh_harmonics: usize,
    teeth: u32,
    natural_frequencies_hz: &[f64],
) -> Result<Vec<PathBuf>> {
    let (lo, hi) = rpm_range;
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
        return Err(Error::invalid(
            "rpm_range",
            format!("{lo}..{hi}"),
            "finite speeds 0 <= lo < hi (rpm)",
        ));
    }
    if mesh_harmonics == 0 || teeth == 0 {
        return Err(Error::invalid(
            "campbell",
            format!("{mesh_harmonics} harmonics, {teeth} teeth"),
            "at least one harmonic and one tooth",
        ));
    }
    let z = f64::from(teeth);
    let line_f = |n: usize, rpm: f64| n as f64 * z * rpm / 60.0;
    let naturals: Vec<f64> = natural_frequencies_hz
        .iter()
        .copied()
        .filter(|f| f.is_finite() && *f > 0.0)
        .collect();
    let f_top = line_f(mesh_harmonics, hi).max(naturals.iter().copied().fold(0.0, f64::max));
    let y_range = (0.0, 1.06 * f_top);
    let mut lines: Vec<Line> = (1..=mesh_harmonics)
        .map(|n| Line {
            name: Some(format!("{n}× mesh: {n}·{teeth}·rpm/60")),
            points: vec![(lo, line_f(n, lo)), (hi, line_f(n, hi))],
            color: palette(n - 1),
            width: 2,
            dashed: false,
        })
        .collect();
    let grey = RGBColor(110, 110, 110);
    let mut notes = Vec::new();
    let mut marks = Vec::new();
    for (i, &f) in naturals.iter().enumerate() {
        lines.push(Line {
            name: (i == 0).then(|| "natural frequencies".to_string()),
            points: vec![(lo, f), (hi, f)],
            color: grey,
            width: 1,
            dashed: true,
        });
        notes.push((
            format!("{} Hz", fmt_number(f, 1)),
            (lo + 0.01 * (hi - lo), f + 0.02 * f_top),
            grey,
        ));
        for n in 1..=mesh_harmonics {
            let rpm = 60.0 * f / (n as f64 * z);
            if (lo..=hi).contains(&rpm) {
                marks.push(((rpm, f), RGBColor(0, 0, 0)));
            }
        }
    }
    let fig = Lines {
        title,
        x_label: "pinion speed (rpm)",
        y_label: "frequency (Hz)",
        x_range: (lo, hi),
        y_range,
        lines,
        notes,
        marks,
        legend: true,
    };
    render(path_stem.as_ref(), &fig)
}

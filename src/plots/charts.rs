//! Line charts: plain x–y lines, rpm waterfalls of spectra and Campbell diagrams.

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

use super::frame::{Entry, Sample};
use super::lines::{Axis, Labels, Line, Lines, Mark};
use super::ticks::all_integer;
use super::{
    axis_range, finite_range, fmt_number, is_finite_point, palette, render, viridis, Marker,
    RpmSpectrum, Series, Style,
};
use crate::config::registry::axis_label;
use crate::error::{Error, Result};

const GREY: RGBColor = RGBColor(110, 110, 110);

fn colour_of(style: &Style) -> RGBColor {
    style.hue.map_or(GREY, palette)
}

fn line_entry(text: &str, colour: RGBColor, style: &Style) -> Entry {
    Entry {
        text: text.to_string(),
        sample: Sample::Line {
            colour,
            width: style.width,
            dashed: style.dashed,
            opacity: style.opacity,
        },
    }
}

/// A line chart built up line by line: styled lines with a legend beside the
/// plot, labelled events (vertical dashed lines, labels above the plot) and
/// hollow circles for points shown apart (e.g. data left out of the lines).
/// The y axis covers the finite data ±5 %; whole-number x data get whole-number
/// ticks. Units belong in the labels, e.g. `"frequency [Hz]"`.
#[derive(Debug, Clone, Default)]
pub struct LineChart {
    title: String,
    x_label: String,
    y_label: String,
    lines: Vec<(Series, Style)>,
    points: Vec<(Series, Option<usize>)>,
    markers: Vec<Marker>,
    x_ticks: Option<Vec<f64>>,
    x_padding: f64,
    x_from: Option<f64>,
}

impl LineChart {
    /// An empty chart with a title and axis labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        LineChart {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            ..LineChart::default()
        }
    }

    /// Add a line: listed in the legend in the order added, drawn wider
    /// lines first (so a narrow line on a wide one shows both), then in the
    /// order added.
    pub fn line(mut self, series: Series, style: Style) -> Self {
        self.lines.push((series, style));
        self
    }

    /// Add hollow circles at `series`' points, with a legend entry; `hue`
    /// is a palette index (`None`: grey).
    pub fn points(mut self, series: Series, hue: Option<usize>) -> Self {
        self.points.push((series, hue));
        self
    }

    /// Add labelled events on the x axis (those outside the data are not drawn).
    pub fn markers(mut self, markers: &[Marker]) -> Self {
        self.markers.extend_from_slice(markers);
        self
    }

    /// Put the x ticks here instead of at a nice step.
    pub fn x_ticks(mut self, ticks: Vec<f64>) -> Self {
        self.x_ticks = Some(ticks);
        self
    }

    /// Widen the x range by this fraction of the data's span on each side
    /// (e.g. so that a peak at the last point is not on the frame).
    pub fn x_padding(mut self, frac: f64) -> Self {
        self.x_padding = frac.max(0.0);
        self
    }

    /// Start the x axis at `x` or before (e.g. the start of a run whose
    /// first data point comes later, so that an event there is shown).
    pub fn x_from(mut self, x: f64) -> Self {
        self.x_from = x.is_finite().then_some(x);
        self
    }

    /// Write `<path_stem>.svg` and `<path_stem>.png`; returns both paths.
    pub fn render(&self, path_stem: impl AsRef<Path>) -> Result<Vec<PathBuf>> {
        let finite: Vec<(f64, f64)> = self
            .lines
            .iter()
            .map(|(s, _)| s)
            .chain(self.points.iter().map(|(s, _)| s))
            .flat_map(|s| s.points.iter().copied())
            .filter(is_finite_point)
            .collect();
        let xs = finite.iter().map(|p| p.0).chain(self.x_from);
        let x_range = axis_range(finite_range(xs), self.x_padding);
        let y_range = axis_range(finite_range(finite.iter().map(|p| p.1)), 0.05);
        let mut legend = Vec::new();
        let mut lines = Vec::new();
        // Legend in the order added; wider lines drawn first (underneath).
        let mut order: Vec<usize> = (0..self.lines.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(self.lines[i].1.width));
        for (s, style) in &self.lines {
            legend.push(line_entry(&s.name, colour_of(style), style));
        }
        for (s, style) in order.iter().map(|&i| &self.lines[i]) {
            let colour = colour_of(style);
            lines.push(Line {
                points: s.points.clone(),
                colour,
                width: style.width,
                dashed: style.dashed,
                opacity: style.opacity,
            });
        }
        let mut marks = Vec::new();
        for (s, hue) in &self.points {
            let colour = hue.map_or(GREY, palette);
            marks.extend(
                s.points
                    .iter()
                    .filter(|p| is_finite_point(p))
                    .map(|&at| Mark {
                        at,
                        colour,
                        filled: false,
                    }),
            );
            legend.push(Entry {
                text: s.name.clone(),
                sample: Sample::Circle {
                    colour,
                    filled: false,
                },
            });
        }
        let mut x = Axis::new(&self.x_label, x_range);
        x.integer = all_integer(finite.iter().map(|p| p.0));
        x.ticks = self.x_ticks.clone();
        let fig = Lines {
            title: self.title.clone(),
            x,
            y: Axis::new(&self.y_label, y_range),
            lines,
            marks,
            events: self.markers.clone(),
            labels: Labels::None,
            legend,
        };
        render(path_stem.as_ref(), &fig)
    }
}

/// A line chart of `series` with a legend, written as `<path_stem>.svg` and
/// `<path_stem>.png`; returns both paths. Axis ranges cover the finite points
/// (y padded by 5 %); non-finite points are skipped and break the line.
/// Units belong in the labels, e.g. `"frequency [Hz]"`, `"L_px [dB re 20 µPa]"`.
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
/// marker's x (within the data's x range), its label above the plot (e.g. a
/// torque step or a surface change in a run-up).
pub fn line_chart_marked(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    markers: &[Marker],
) -> Result<Vec<PathBuf>> {
    series
        .iter()
        .enumerate()
        .fold(LineChart::new(title, x_label, y_label), |c, (i, s)| {
            c.line(s.clone(), Style::solid(i))
        })
        .markers(markers)
        .render(path_stem)
}

/// The unit of a level label "name [unit …]": its first word ("dB").
fn level_unit(label: &str) -> Option<&str> {
    let inner = label.rsplit_once('[')?.1.split(']').next()?;
    inner.split_whitespace().next()
}

/// Spectra stacked by speed: the spectra are sorted by rpm and the k-th
/// (from 0, slowest first) is drawn shifted up by k·`offset_per_step` (in
/// the units of the levels, e.g. 10 dB), labelled with its rpm at its right
/// end, coloured from dark (slow) to light (fast). `x_label` names frequency
/// or harmonic order (whole-number orders get whole-number ticks); `y_label`
/// the level (e.g. "L_px [dB re 20 µPa]"), the offset is appended to it.
/// docs/model.md §9.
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
            "a finite offset >= 0 (level units per speed step)",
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
    let finite: Vec<(f64, f64)> = shifted
        .iter()
        .flatten()
        .copied()
        .filter(is_finite_point)
        .collect();
    let integer = all_integer(finite.iter().map(|p| p.0));
    let x_data = finite_range(finite.iter().map(|p| p.0));
    // Whole-number orders: half an order of room so the end marks are inside.
    let x_range = match (integer, x_data) {
        (true, Some((lo, hi))) => (lo - 0.5, hi + 0.5),
        _ => axis_range(x_data, 0.0),
    };
    let y_range = axis_range(finite_range(finite.iter().map(|p| p.1)), 0.06);
    let n = sorted.len();
    let colour = |k: usize| viridis(0.82 * k as f64 / (n.max(2) - 1) as f64);
    let mut ends = Vec::new();
    let mut lines = Vec::new();
    let mut marks = Vec::new();
    for (k, (s, pts)) in sorted.iter().zip(&shifted).enumerate() {
        let c = colour(k);
        if let Some(&end) = pts.iter().rev().find(|p| is_finite_point(p)) {
            ends.push((format!("{} rpm", fmt_number(s.rpm, 1)), end, c));
        }
        // Marks only where points are sparse (harmonic orders).
        if pts.len() <= 40 {
            marks.extend(pts.iter().filter(|p| is_finite_point(p)).map(|&at| Mark {
                at,
                colour: c,
                filled: true,
            }));
        }
        lines.push(Line {
            points: pts.clone(),
            colour: c,
            width: 2,
            dashed: false,
            opacity: 1.0,
        });
    }
    let offset = fmt_number(offset_per_step, 3);
    let y_label = match level_unit(y_label) {
        Some(unit) => format!("{y_label}, +{offset} {unit} per speed step"),
        None => format!("{y_label}, +{offset} per speed step"),
    };
    let mut x = Axis::new(x_label, x_range);
    x.integer = integer;
    let fig = Lines {
        title: title.to_string(),
        x,
        y: Axis::new(&y_label, y_range),
        lines,
        marks,
        events: Vec::new(),
        labels: Labels::LineEnds(ends),
        legend: Vec::new(),
    };
    render(path_stem.as_ref(), &fig)
}

/// A Campbell diagram: the mesh-harmonic lines f = n·z·rpm/60 (Hz, n = 1..=
/// `mesh_harmonics`, z = `teeth` of the pinion, docs/model.md §1) over `rpm_range`
/// (rpm, lo < hi), with horizontal dashed lines at the natural frequencies (Hz,
/// docs/model.md §7; values ≤ 0 such as the rigid-body mode, and non-finite values,
/// are left out), each labelled, and circles where a harmonic crosses one (a
/// resonance speed 60·f_r/(n·z) rpm); all three are in the legend.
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
    let mut legend = Vec::new();
    let mut lines = Vec::new();
    for n in 1..=mesh_harmonics {
        let style = Style::solid(n - 1);
        lines.push(Line {
            points: vec![(lo, line_f(n, lo)), (hi, line_f(n, hi))],
            colour: palette(n - 1),
            width: style.width,
            dashed: false,
            opacity: 1.0,
        });
        legend.push(line_entry(
            &format!("{n}× mesh: {n}·{teeth}·rpm/60"),
            palette(n - 1),
            &style,
        ));
    }
    let natural = Style {
        hue: None,
        dashed: true,
        width: 1,
        opacity: 1.0,
    };
    let black = RGBColor(0, 0, 0);
    let mut labels = Vec::new();
    let mut marks = Vec::new();
    for &f in &naturals {
        lines.push(Line {
            points: vec![(lo, f), (hi, f)],
            colour: GREY,
            width: natural.width,
            dashed: true,
            opacity: 1.0,
        });
        labels.push((format!("{} Hz", fmt_number(f, 1)), f, GREY));
        for n in 1..=mesh_harmonics {
            let rpm = 60.0 * f / (n as f64 * z);
            if (lo..=hi).contains(&rpm) {
                marks.push(Mark {
                    at: (rpm, f),
                    colour: black,
                    filled: false,
                });
            }
        }
    }
    if !naturals.is_empty() {
        legend.push(line_entry("natural frequency (LTI)", GREY, &natural));
    }
    if !marks.is_empty() {
        legend.push(Entry {
            text: "resonance crossing".into(),
            sample: Sample::Circle {
                colour: black,
                filled: false,
            },
        });
    }
    let fig = Lines {
        title: title.to_string(),
        x: Axis::new(&axis_label("operating.speed_rpm"), (lo, hi)),
        y: Axis::new("frequency [Hz]", y_range),
        lines,
        marks,
        events: Vec::new(),
        labels: Labels::Levels(labels),
        legend,
    };
    render(path_stem.as_ref(), &fig)
}

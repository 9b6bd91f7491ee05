//! Charts of the model's results, written as both `<stem>.svg` and `<stem>.png`.
//!
//! Rendering uses plotters with its `ab_glyph` text engine and the DejaVu Sans
//! font bundled in `assets/DejaVuSans.ttf` (compiled in with `include_bytes!`,
//! licence in `assets/DejaVuSans-LICENSE.txt`), so no system fonts, fontconfig
//! or `/usr/share/fonts` are read at build or run time.
//!
//! - [`line_chart`], x–y lines with a legend (e.g. a spectrum, or SPL vs rpm);
//! - [`waterfall`], spectra (SPL vs frequency or harmonic order, docs/model.md §9)
//!   stacked by rpm with a level offset per rpm step;
//! - [`heat_map`], a value over (x, y), e.g. SPL over (rpm, torque);
//! - [`campbell`], mesh-harmonic lines f = n·z·rpm/60 (docs/model.md §1) over the
//!   natural frequencies (docs/model.md §7).
//!
//! Non-finite points (NaN, ±inf, e.g. the −inf level of a zero pressure) are
//! skipped; a line is broken where they were. Axis ranges follow the finite
//! data. Every function returns the paths written, SVG first.

mod charts;
mod colour;
pub mod compare;
mod frame;
mod heat;
mod lines;
mod ticks;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

pub use charts::{campbell, line_chart, line_chart_marked, waterfall, LineChart};
pub use colour::{palette_rgb, ColourScale};
pub use heat::{heat_map, heat_map_cells, Cell};

pub(crate) use colour::{diverging, palette, viridis};

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`).
static FONT_TTF: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Picture size in pixels (PNG) and user units (SVG).
pub const SIZE: (u32, u32) = (1024, 640);

/// The parameter or option named in plot errors.
const PLOT_PARAM: &str = "--plot";

/// A labelled event on the x axis of a [`line_chart_marked`].
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Where, in x units.
    pub x: f64,
    /// What happened there, e.g. "45.2 N·m".
    pub label: String,
}

/// How a line of a [`LineChart`] is drawn: a palette colour (the same index
/// gives the same hue), solid or dashed, its width (px) and opacity (0–1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Index into the line palette ([`palette_rgb`]); `None` is grey.
    pub hue: Option<usize>,
    pub dashed: bool,
    pub width: u32,
    pub opacity: f64,
}

impl Style {
    /// A solid 2 px line of palette colour `hue`.
    pub fn solid(hue: usize) -> Self {
        Style {
            hue: Some(hue),
            dashed: false,
            width: 2,
            opacity: 1.0,
        }
    }

    /// A dashed 2 px line of palette colour `hue`.
    pub fn dashed(hue: usize) -> Self {
        Style {
            dashed: true,
            ..Style::solid(hue)
        }
    }

    /// This style with another width (px).
    pub fn width(self, width: u32) -> Self {
        Style { width, ..self }
    }

    /// This style with another opacity (0–1).
    pub fn opacity(self, opacity: f64) -> Self {
        Style { opacity, ..self }
    }
}

/// One named line of a [`line_chart`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points in drawing order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series from a name and points.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
        }
    }
}

/// One spectrum of a [`waterfall`]: levels (e.g. dB re 20 µPa) against
/// frequency (Hz) or harmonic order at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct RpmSpectrum {
    /// Pinion speed, rpm.
    pub rpm: f64,
    /// (frequency or order, level) points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

/// Register the bundled font with plotters once, for every family name
/// plotters may ask for.
fn ensure_font() -> Result<()> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        for family in ["sans-serif", "serif", "monospace"] {
            plotters::style::register_font(family, FontStyle::Normal, FONT_TTF).map_err(|_| {
                "the bundled font assets/DejaVuSans.ttf is not a valid TrueType font"
            })?;
        }
        Ok(())
    })
    .clone()
    .map_err(Error::Unsupported)
}

/// Result of drawing on a backend.
pub(crate) type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A chart that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Draw onto a white root area of [`SIZE`].
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s: OsString = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn draw_on<DB: DrawingBackend>(backend: DB, fig: &impl Figure) -> DrawResult<DB> {
    let root = backend.into_drawing_area();
    root.fill(&WHITE)?;
    fig.draw(&root)?;
    root.present()
}

/// Write `fig` as `<stem>.svg` and `<stem>.png` (creating the folder).
pub(crate) fn render(stem: &Path, fig: &impl Figure) -> Result<Vec<PathBuf>> {
    ensure_font()?;
    let svg = with_suffix(stem, "svg");
    let png = with_suffix(stem, "png");
    let fail =
        |p: &Path, e: &dyn std::fmt::Display| Error::file(PLOT_PARAM, p.display().to_string(), e);
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(dir, &e))?;
    }
    draw_on(SVGBackend::new(&svg, SIZE), fig).map_err(|e| fail(&svg, &e))?;
    draw_on(BitMapBackend::new(&png, SIZE), fig).map_err(|e| fail(&png, &e))?;
    // The bitmap backend reports some write failures only on drop: check.
    for p in [&svg, &png] {
        if !p.is_file() {
            return Err(fail(p, &"the file was not written"));
        }
    }
    Ok(vec![svg, png])
}

/// Points with both coordinates finite.
pub(crate) fn is_finite_point(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Split a polyline at its non-finite points into runs of finite points.
pub(crate) fn segments(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        if is_finite_point(p) {
            cur.push(*p);
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// [min, max] of the finite values, if any.
pub(crate) fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// An axis range from a data range: widened by `frac` of the span on each
/// side; a single value gets ±5 % of itself (±1 at zero); no data gives 0–1.
pub(crate) fn axis_range(range: Option<(f64, f64)>, frac: f64) -> (f64, f64) {
    match range {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi > lo => {
            let pad = (hi - lo) * frac;
            (lo - pad, hi + pad)
        }
        Some((v, _)) => {
            let pad = if v == 0.0 { 1.0 } else { 0.05 * v.abs() };
            (v - pad, v + pad)
        }
    }
}

/// A number for labels: at most `decimals` decimals, trailing zeros dropped
/// (9000.0 → "9000", 2.50 → "2.5"); tiny magnitudes in exponent form.
pub(crate) fn fmt_number(v: f64, decimals: usize) -> String {
    if v != 0.0 && v.abs() < 1.0e-3 {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Font family and sizes used by every chart (pixels).
pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_PX: u32 = 24;
pub(crate) const LABEL_PX: u32 = 16;
pub(crate) const TICK_PX: u32 = 14;

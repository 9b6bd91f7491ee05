//! Heat maps: a value over (x, y) cells with a colour bar.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::frame::titled;
use super::lines::{axes_chart, Axis};
use super::ticks::all_integer;
use super::{
    axis_range, diverging, finite_range, fmt_number, render, viridis, ColourScale, DrawResult,
    Figure, FONT, LABEL_PX, TICK_PX,
};
use crate::error::Result;

/// Width of the colour-bar panel, pixels.
const BAR_PANEL_PX: u32 = 150;

/// One cell of a [`heat_map_cells`]: the rectangle `x[0]..x[1]` ×
/// `y[0]..y[1]` (data units) and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub value: f64,
}

/// Sorted distinct finite values and the edges of the cells centred on them
/// (half-way to the neighbours; a lone value gets ±5 % of itself, ±1 at zero).
fn cell_edges(mut centres: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    centres.retain(|v| v.is_finite());
    centres.sort_by(f64::total_cmp);
    centres.dedup();
    let n = centres.len();
    let mut edges = Vec::with_capacity(n + 1);
    match n {
        0 => {}
        1 => {
            let (lo, hi) = axis_range(Some((centres[0], centres[0])), 0.0);
            edges.push(lo);
            edges.push(hi);
        }
        _ => {
            edges.push(centres[0] - (centres[1] - centres[0]) / 2.0);
            for w in centres.windows(2) {
                edges.push((w[0] + w[1]) / 2.0);
            }
            edges.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
        }
    }
    (centres, edges)
}

struct HeatMap<'a> {
    title: &'a str,
    x: Axis,
    y: Axis,
    value_label: &'a str,
    cells: Vec<Cell>,
    v_range: (f64, f64),
    scale: ColourScale,
}

impl HeatMap<'_> {
    fn colour(&self, v: f64) -> RGBColor {
        let (lo, hi) = self.v_range;
        let t = (v - lo) / (hi - lo);
        match self.scale {
            ColourScale::Sequential => viridis(t),
            ColourScale::Diverging => diverging(t),
        }
    }
}

impl Figure for HeatMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = titled(root, self.title)?;
        let (w, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(w.saturating_sub(BAR_PANEL_PX));
        let mut chart = axes_chart(&main, &self.x, &self.y, (8, 12), false)?;
        chart.draw_series(self.cells.iter().map(|c| {
            Rectangle::new(
                [(c.x[0], c.y[0]), (c.x[1], c.y[1])],
                self.colour(c.value).filled(),
            )
        }))?;

        // Colour bar: the value range as 128 stacked slices.
        let (v0, v1) = self.v_range;
        let (vc, vd) = Axis::new(self.value_label, self.v_range).coord(8);
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(8)
            .margin_bottom(12 + 50)
            .margin_right(20)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, vc)?;
        let fv = move |v: &f64| fmt_number(*v, vd);
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.value_label)
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .y_label_formatter(&fv)
            .draw()?;
        let steps = 128;
        scale.draw_series((0..steps).map(|i| {
            let a = v0 + (v1 - v0) * i as f64 / steps as f64;
            let b = v0 + (v1 - v0) * (i + 1) as f64 / steps as f64;
            let mid = 0.5 * (a + b);
            Rectangle::new([(0.0, a), (1.0, b)], self.colour(mid).filled())
        }))?;
        Ok(())
    }
}

/// A heat map of `cells` = (x, y, value), written as `<path_stem>.svg` and
/// `<path_stem>.png`; returns both paths. The cells form a (possibly uneven)
/// grid: each is drawn from half-way to its neighbours in x and y, coloured by
/// value on the viridis scale, with a colour bar titled `value_label` (e.g.
/// "L_max [dB re 20 µPa]"). Cells with a non-finite x, y or value are left
/// blank; the colour scale covers the finite values.
pub fn heat_map(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    cells: &[(f64, f64, f64)],
    value_label: &str,
) -> Result<Vec<PathBuf>> {
    let good: Vec<(f64, f64, f64)> = cells
        .iter()
        .copied()
        .filter(|c| c.0.is_finite() && c.1.is_finite() && c.2.is_finite())
        .collect();
    let (xs, x_edges) = cell_edges(good.iter().map(|c| c.0).collect());
    let (ys, y_edges) = cell_edges(good.iter().map(|c| c.1).collect());
    let index = |centres: &[f64], v: f64| centres.partition_point(|&c| c < v);
    let rects: Vec<Cell> = good
        .iter()
        .map(|&(x, y, value)| {
            let (i, j) = (index(&xs, x), index(&ys, y));
            Cell {
                x: [x_edges[i], x_edges[i + 1]],
                y: [y_edges[j], y_edges[j + 1]],
                value,
            }
        })
        .collect();
    heat_map_cells(
        path_stem,
        title,
        x_label,
        y_label,
        &rects,
        value_label,
        ColourScale::Sequential,
    )
}

/// A heat map of explicit cell rectangles (e.g. the speed bins of a report),
/// coloured on `scale`: [`ColourScale::Sequential`] over the finite values'
/// range, or [`ColourScale::Diverging`] symmetric about 0 (0 is neutral).
/// An axis whose cell centres are all whole numbers (harmonic orders) gets
/// whole-number ticks. Cells with a non-finite coordinate or value are left out.
pub fn heat_map_cells(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    cells: &[Cell],
    value_label: &str,
    scale: ColourScale,
) -> Result<Vec<PathBuf>> {
    let good: Vec<Cell> = cells
        .iter()
        .copied()
        .filter(|c| c.x.iter().chain(&c.y).all(|v| v.is_finite()) && c.value.is_finite())
        .collect();
    let centre = |r: [f64; 2]| 0.5 * (r[0] + r[1]);
    let span = |f: &dyn Fn(&Cell) -> [f64; 2]| finite_range(good.iter().flat_map(f));
    let mut x = Axis::new(x_label, axis_range(span(&|c| c.x), 0.0));
    x.integer = all_integer(good.iter().map(|c| centre(c.x)));
    let mut y = Axis::new(y_label, axis_range(span(&|c| c.y), 0.0));
    y.integer = all_integer(good.iter().map(|c| centre(c.y)));
    let values = finite_range(good.iter().map(|c| c.value));
    let v_range = match scale {
        ColourScale::Sequential => axis_range(values, 0.0),
        ColourScale::Diverging => {
            let m = values.map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()));
            let m = if m > 0.0 { m } else { 1.0 };
            (-m, m)
        }
    };
    let fig = HeatMap {
        title,
        x,
        y,
        value_label,
        cells: good,
        v_range,
        scale,
    };
    render(path_stem.as_ref(), &fig)
}

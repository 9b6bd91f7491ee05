//! The figure behind every line chart: polylines, marks, labelled events,
//! labels at line ends or on horizontal lines, and a legend beside the plot.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::frame::{
    dashes, draw_legend, legend_width, text_size, titled, Drawn, Entry, DASH_PX, GAP_PX,
};
use super::ticks::{decimals_for, lanes, nice_ticks, spread, Ticked};
use super::{fmt_number, segments, DrawResult, Figure, Marker, FONT, LABEL_PX, TICK_PX};

/// One polyline.
pub(crate) struct Line {
    pub points: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub width: u32,
    pub dashed: bool,
    pub opacity: f64,
}

/// A small circle in data coordinates.
pub(crate) struct Mark {
    pub at: (f64, f64),
    pub colour: RGBColor,
    pub filled: bool,
}

/// Text placed by the figure so that no two overlap.
pub(crate) enum Labels {
    None,
    /// At the right end of a line (x, y), in the right margin, moved apart
    /// vertically, with a leader line from the end of the line.
    LineEnds(Vec<(String, (f64, f64), RGBColor)>),
    /// Just above horizontal lines at y, right-aligned near the right edge,
    /// moved into columns to the left where they would overlap.
    Levels(Vec<(String, f64, RGBColor)>),
}

/// An axis: label, range and whether its ticks are whole numbers (or given).
pub(crate) struct Axis {
    pub label: String,
    pub range: (f64, f64),
    pub integer: bool,
    pub ticks: Option<Vec<f64>>,
}

impl Axis {
    pub fn new(label: &str, range: (f64, f64)) -> Self {
        Axis {
            label: label.to_string(),
            range,
            integer: false,
            ticks: None,
        }
    }

    /// Tick positions and the decimals of their labels.
    pub fn ticks(&self, max: usize) -> (Vec<f64>, usize) {
        let (lo, hi) = self.range;
        match &self.ticks {
            Some(t) => {
                let t: Vec<f64> = t
                    .iter()
                    .copied()
                    .filter(|v| (lo..=hi).contains(v))
                    .collect();
                let d = t.iter().map(|v| decimals_for(v.abs())).max().unwrap_or(0);
                (t, d)
            }
            None => {
                let (t, step) = nice_ticks(lo, hi, max, self.integer);
                (t, decimals_for(step))
            }
        }
    }

    /// The plotters axis and the decimals of its tick labels.
    pub fn coord(&self, max: usize) -> (Ticked, usize) {
        let (t, d) = self.ticks(max);
        (Ticked::new(self.range, t), d)
    }
}

/// A chart on `area` over `x` × `y` with both axes drawn: labels, ticks at
/// [`Axis::ticks`] and, with `grid`, light grid lines at the ticks; `margins`
/// are the top and right margins, pixels.
pub(crate) fn axes_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: &Axis,
    y: &Axis,
    (top, right): (u32, u32),
    grid: bool,
) -> Drawn<DB, ChartContext<'a, DB, Cartesian2d<Ticked, Ticked>>> {
    let (xc, xd) = x.coord(10);
    let (yc, yd) = y.coord(8);
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .margin_top(top)
        .margin_right(right)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(xc, yc)?;
    let fx = move |v: &f64| fmt_number(*v, xd);
    let fy = move |v: &f64| fmt_number(*v, yd);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x.label.as_str())
        .y_desc(y.label.as_str())
        .axis_desc_style((FONT, LABEL_PX))
        .label_style((FONT, TICK_PX))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(RGBColor(230, 230, 230))
        .light_line_style(TRANSPARENT);
    if !grid {
        mesh.disable_mesh();
    }
    mesh.draw()?;
    Ok(chart)
}

pub(crate) struct Lines {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub lines: Vec<Line>,
    pub marks: Vec<Mark>,
    /// Vertical dashed lines with their labels above the plotting area.
    pub events: Vec<Marker>,
    pub labels: Labels,
    pub legend: Vec<Entry>,
}

const GREY: RGBColor = RGBColor(110, 110, 110);
/// Height of one row of event labels above the plot, pixels.
const EVENT_ROW_PX: u32 = TICK_PX + 6;
/// Event label rows reserved at most.
const EVENT_ROWS: usize = 3;

impl Lines {
    /// Width of the right margin for line-end labels, pixels.
    fn end_label_room<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<u32, DrawingAreaErrorKind<DB::ErrorType>> {
        let mut w = 0;
        if let Labels::LineEnds(l) = &self.labels {
            for (t, _, _) in l {
                w = w.max(text_size(root, t, TICK_PX)?.0 + 28);
            }
        }
        Ok(w)
    }
}

impl Figure for Lines {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = titled(root, &self.title)?;
        let legend_w = legend_width(root, &self.legend)?;
        let (w, _) = body.dim_in_pixel();
        let (main, panel) =
            body.split_horizontally(w - legend_w - if legend_w > 0 { 16 } else { 0 });
        let rows = self.events.len().min(EVENT_ROWS) as u32;
        let top = 8 + rows * EVENT_ROW_PX + if rows > 0 { 6 } else { 0 };
        let right = 16 + self.end_label_room(root)?;
        let mut chart = axes_chart(&main, &self.x, &self.y, (top, right), true)?;
        for line in &self.lines {
            let style = line.colour.mix(line.opacity).stroke_width(line.width);
            for seg in segments(&line.points) {
                if line.dashed {
                    chart.draw_series(DashedLineSeries::new(
                        seg.iter().copied(),
                        DASH_PX as u32,
                        GAP_PX as u32,
                        style,
                    ))?;
                } else {
                    chart.draw_series(LineSeries::new(seg.iter().copied(), style))?;
                }
                if seg.len() == 1 {
                    chart.draw_series(std::iter::once(Circle::new(seg[0], 3, style.filled())))?;
                }
            }
        }
        chart.draw_series(self.marks.iter().map(|m| {
            let style = if m.filled {
                m.colour.filled()
            } else {
                m.colour.stroke_width(2)
            };
            Circle::new(m.at, 4, style)
        }))?;

        let (px, py) = chart.plotting_area().get_pixel_range();
        let at = |p: (f64, f64)| chart.backend_coord(&p);
        let text = |h: HPos, v: VPos, c: RGBColor| TextStyle {
            font: (FONT, TICK_PX).into_font(),
            color: c.to_backend_color(),
            pos: Pos::new(h, v),
        };
        // Events: dashed vertical lines, labels in rows above the plot.
        let (x0, x1) = self.x.range;
        let shown: Vec<&Marker> = self
            .events
            .iter()
            .filter(|m| m.x.is_finite() && (x0..=x1).contains(&m.x))
            .collect();
        let mut spans = Vec::new();
        for m in &shown {
            let x = at((m.x, self.y.range.0)).0;
            let (tw, _) = text_size(root, &m.label, TICK_PX)?;
            let tw = tw as i32;
            // Centred on the line, but inside the plot's width.
            let left = (x - tw / 2).clamp(px.start, (px.end - tw).max(px.start));
            spans.push((x, left, tw));
        }
        let lane = lanes(
            &spans
                .iter()
                .map(|&(_, l, w)| (f64::from(l), f64::from(l + w)))
                .collect::<Vec<_>>(),
            8.0,
        );
        for ((m, &(x, left, _)), &row) in shown.iter().zip(&spans).zip(&lane) {
            let row = row.min(EVENT_ROWS - 1) as i32;
            let y = py.start - 4 - row * EVENT_ROW_PX as i32;
            // The dashed line reaches up to its label's row.
            for d in dashes(y, py.end, x) {
                let [(a, b), (c, e)] = d;
                root.draw(&PathElement::new(
                    vec![(b, a), (e, c)],
                    GREY.stroke_width(1),
                ))?;
            }
            root.draw(&Text::new(
                m.label.clone(),
                (left, y),
                text(HPos::Left, VPos::Bottom, GREY),
            ))?;
        }
        match &self.labels {
            Labels::None => {}
            Labels::LineEnds(items) => {
                let ends: Vec<(i32, i32)> = items.iter().map(|(_, p, _)| at(*p)).collect();
                let ys: Vec<f64> = ends.iter().map(|e| f64::from(e.1)).collect();
                let placed = spread(
                    &ys,
                    f64::from(TICK_PX + 3),
                    f64::from(py.start),
                    f64::from(py.end),
                );
                let lx = px.end + 14;
                for ((label, _, c), (end, y)) in items.iter().zip(ends.iter().zip(placed)) {
                    let y = y.round() as i32;
                    root.draw(&PathElement::new(
                        vec![(end.0 + 4, end.1), (lx - 3, y)],
                        c.mix(0.6).stroke_width(1),
                    ))?;
                    root.draw(&Text::new(
                        label.clone(),
                        (lx, y),
                        text(HPos::Left, VPos::Center, *c),
                    ))?;
                }
            }
            Labels::Levels(items) => {
                let mut boxes = Vec::new();
                let mut widest = 0;
                for (label, y, _) in items {
                    let (tw, _) = text_size(root, label, TICK_PX)?;
                    widest = widest.max(tw as i32);
                    let base = at((x0, *y)).1 - 3;
                    boxes.push((f64::from(base) - f64::from(TICK_PX), f64::from(base)));
                }
                let lane = lanes(&boxes, 3.0);
                for (((label, _, c), (_, base)), col) in items.iter().zip(&boxes).zip(lane) {
                    let right = px.end - 6 - col as i32 * (widest + 14);
                    // A pale box so that lines crossing the label do not strike it.
                    let (tw, _) = text_size(root, label, TICK_PX)?;
                    let top = (*base as i32) - TICK_PX as i32 - 1;
                    root.draw(&Rectangle::new(
                        [(right - tw as i32 - 3, top), (right + 3, *base as i32 + 2)],
                        WHITE.mix(0.85).filled(),
                    ))?;
                    root.draw(&Text::new(
                        label.clone(),
                        (right, *base as i32),
                        text(HPos::Right, VPos::Bottom, *c),
                    ))?;
                }
            }
        }
        let (pw, _) = panel.dim_in_pixel();
        if legend_w > 0 && pw > 0 {
            let (bx, _) = panel.get_base_pixel();
            draw_legend(root, &self.legend, (bx, py.start), legend_w)?;
        }
        Ok(())
    }
}

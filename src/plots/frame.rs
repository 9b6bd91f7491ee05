//! What surrounds a chart's plotting area: the title and the legend, drawn in
//! pixels so that they keep clear of the frame and of each other.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{FONT, TICK_PX, TITLE_PX};

/// Result of a drawing step that returns a value.
pub(crate) type Drawn<DB, T> =
    std::result::Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Space above the title and between title and chart, pixels.
const TITLE_TOP_PX: i32 = 14;
const TITLE_GAP_PX: u32 = 10;
/// Least distance of the title from the left and right edges, pixels.
const TITLE_SIDE_PX: u32 = 24;

/// Width and height of `text` in `style`, pixels.
pub(crate) fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    px: u32,
) -> Drawn<DB, (u32, u32)> {
    area.estimate_text_size(text, &TextStyle::from((FONT, px).into_font()))
}

/// Draw `title` centred at the top of `root`, in the largest size up to
/// [`TITLE_PX`] (at least 12 px) that keeps it [`TITLE_SIDE_PX`] from both
/// edges; returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Drawn<DB, DrawingArea<DB, Shift>> {
    let (w, _) = root.dim_in_pixel();
    let room = w.saturating_sub(2 * TITLE_SIDE_PX);
    let mut px = TITLE_PX;
    while px > 12 && text_size(root, title, px)?.0 > room {
        px -= 1;
    }
    let style = TextStyle::from((FONT, px).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    root.draw(&Text::new(
        title.to_string(),
        ((w / 2) as i32, TITLE_TOP_PX),
        style,
    ))?;
    let (_, h) = text_size(root, title, px)?;
    Ok(root
        .split_vertically(TITLE_TOP_PX as u32 + h.max(px) + TITLE_GAP_PX)
        .1)
}

/// How a legend entry's sample is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Sample {
    Line {
        colour: RGBColor,
        width: u32,
        dashed: bool,
        opacity: f64,
    },
    Circle {
        colour: RGBColor,
        filled: bool,
    },
}

/// One legend row: a sample and its text.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub text: String,
    pub sample: Sample,
}

/// Row height, sample length and padding of a legend, pixels.
const ROW_PX: i32 = TICK_PX as i32 + 8;
const SAMPLE_PX: i32 = 30;
const PAD_PX: i32 = 8;
/// Dash and gap of dashed lines, pixels (also used by the charts).
pub(crate) const DASH_PX: i32 = 8;
pub(crate) const GAP_PX: i32 = 5;

/// Width of the legend box of `entries` (0 when there are none), pixels.
pub(crate) fn legend_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Drawn<DB, u32> {
    let mut widest = 0;
    for e in entries {
        widest = widest.max(text_size(area, &e.text, TICK_PX)?.0);
    }
    Ok(if entries.is_empty() {
        0
    } else {
        widest + (SAMPLE_PX + 3 * PAD_PX) as u32
    })
}

/// The dashes of a horizontal dashed line from x0 to x1 at y, pixels.
pub(crate) fn dashes(x0: i32, x1: i32, y: i32) -> Vec<[(i32, i32); 2]> {
    let mut out = Vec::new();
    let mut x = x0;
    while x < x1 {
        out.push([(x, y), ((x + DASH_PX).min(x1), y)]);
        x += DASH_PX + GAP_PX;
    }
    out
}

/// Draw the legend box of `entries` with its top-left corner at `at` (pixels
/// of `root`), `width` wide (from [`legend_width`]).
pub(crate) fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    at: (i32, i32),
    width: u32,
) -> Drawn<DB, ()> {
    if entries.is_empty() {
        return Ok(());
    }
    let (x0, y0) = at;
    let h = ROW_PX * entries.len() as i32 + PAD_PX;
    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + width as i32, y0 + h)],
        WHITE.mix(0.85).filled(),
    ))?;
    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + width as i32, y0 + h)],
        RGBColor(160, 160, 160),
    ))?;
    let text = TextStyle::from((FONT, TICK_PX).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, e) in entries.iter().enumerate() {
        let y = y0 + PAD_PX / 2 + ROW_PX * k as i32 + ROW_PX / 2;
        let (sx0, sx1) = (x0 + PAD_PX, x0 + PAD_PX + SAMPLE_PX);
        match e.sample {
            Sample::Line {
                colour,
                width,
                dashed,
                opacity,
            } => {
                let style = colour.mix(opacity).stroke_width(width);
                let pieces = if dashed {
                    dashes(sx0, sx1, y)
                } else {
                    vec![[(sx0, y), (sx1, y)]]
                };
                for p in pieces {
                    root.draw(&PathElement::new(p.to_vec(), style))?;
                }
            }
            Sample::Circle { colour, filled } => {
                let style = if filled {
                    colour.filled()
                } else {
                    colour.stroke_width(2)
                };
                root.draw(&Circle::new(((sx0 + sx1) / 2, y), 5, style))?;
            }
        }
        root.draw(&Text::new(e.text.clone(), (sx1 + PAD_PX, y), text.clone()))?;
    }
    Ok(())
}

//! Reading the charts back: the text, strokes, rectangles and circles of a
//! plotters SVG in pixels, and the PNG's pixels, so that tests can check what
//! a person sees (overlaps, colours, margins). Included with
//! `#[path = "common/svg.rs"] mod svg;` by the test files that draw charts.
#![allow(dead_code)]

use std::path::Path;

/// A text element and its box (pixels; width estimated from the glyph count).
#[derive(Debug, Clone)]
pub struct TextBox {
    pub text: String,
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    /// Drawn rotated (the y axis label).
    pub rotated: bool,
    pub anchor: String,
}

impl TextBox {
    pub fn overlaps(&self, o: &TextBox) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    pub fn centre(&self) -> (f64, f64) {
        (0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))
    }
}

/// A line or polyline.
#[derive(Debug, Clone)]
pub struct Stroke {
    pub rgb: (u8, u8, u8),
    pub width: f64,
    pub opacity: f64,
    pub points: Vec<(f64, f64)>,
}

/// A filled rectangle.
#[derive(Debug, Clone)]
pub struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
    pub fill: Option<(u8, u8, u8)>,
    pub opacity: f64,
}

#[derive(Debug, Clone)]
pub struct CircleEl {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    pub filled: bool,
    pub rgb: (u8, u8, u8),
}

pub struct Svg {
    pub texts: Vec<TextBox>,
    pub strokes: Vec<Stroke>,
    pub rects: Vec<Rect>,
    pub circles: Vec<CircleEl>,
    pub width: f64,
    pub height: f64,
}

fn colour(s: &str) -> Option<(u8, u8, u8)> {
    let h = s.strip_prefix('#')?;
    let p = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some((p(0)?, p(2)?, p(4)?))
}

impl Svg {
    pub fn read(path: &Path) -> Svg {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{} is not well-formed XML: {e}", path.display()));
        let root = doc.root_element();
        let num = |n: &roxmltree::Node, a: &str| -> f64 {
            n.attribute(a).and_then(|v| v.parse().ok()).unwrap_or(0.0)
        };
        let mut svg = Svg {
            texts: Vec::new(),
            strokes: Vec::new(),
            rects: Vec::new(),
            circles: Vec::new(),
            width: num(&root, "width"),
            height: num(&root, "height"),
        };
        for n in doc.descendants() {
            match n.tag_name().name() {
                "text" => {
                    let t = n.text().unwrap_or("").trim().to_string();
                    let px = num(&n, "font-size") * 1.24;
                    let w = 0.62 * px * t.chars().count() as f64;
                    let (x, y) = (num(&n, "x"), num(&n, "y"));
                    let anchor = n.attribute("text-anchor").unwrap_or("start").to_string();
                    let x0 = match anchor.as_str() {
                        "middle" => x - w / 2.0,
                        "end" => x - w,
                        _ => x,
                    };
                    let y0 = match n.attribute("dy").unwrap_or("") {
                        "0.76em" => y,
                        "0.5ex" => y - 0.5 * px,
                        _ => y - px,
                    };
                    let rotated = n.attribute("transform").is_some();
                    svg.texts.push(TextBox {
                        text: t,
                        x0,
                        x1: x0 + w,
                        y0,
                        y1: y0 + px,
                        rotated,
                        anchor,
                    });
                }
                "line" | "polyline" => {
                    let points = if n.tag_name().name() == "line" {
                        vec![
                            (num(&n, "x1"), num(&n, "y1")),
                            (num(&n, "x2"), num(&n, "y2")),
                        ]
                    } else {
                        n.attribute("points")
                            .unwrap_or("")
                            .split_whitespace()
                            .filter_map(|p| {
                                let (x, y) = p.split_once(',')?;
                                Some((x.parse().ok()?, y.parse().ok()?))
                            })
                            .collect()
                    };
                    svg.strokes.push(Stroke {
                        rgb: n.attribute("stroke").and_then(colour).unwrap_or((0, 0, 0)),
                        width: num(&n, "stroke-width"),
                        opacity: n
                            .attribute("opacity")
                            .and_then(|v| v.parse().ok())
                            .unwrap_or(1.0),
                        points,
                    });
                }
                "rect" => svg.rects.push(Rect {
                    x: num(&n, "x"),
                    y: num(&n, "y"),
                    w: num(&n, "width"),
                    h: num(&n, "height"),
                    fill: n.attribute("fill").and_then(colour),
                    opacity: n
                        .attribute("opacity")
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(1.0),
                }),
                "circle" => {
                    let fill = n.attribute("fill").and_then(colour);
                    svg.circles.push(CircleEl {
                        x: num(&n, "cx"),
                        y: num(&n, "cy"),
                        r: num(&n, "r"),
                        filled: fill.is_some(),
                        rgb: fill
                            .or_else(|| n.attribute("stroke").and_then(colour))
                            .unwrap_or((0, 0, 0)),
                    });
                }
                _ => {}
            }
        }
        svg
    }

    pub fn text(&self, needle: &str) -> Option<&TextBox> {
        self.texts.iter().find(|t| t.text.contains(needle))
    }

    /// The plotting area (x0, y0, x1, y1): the extent of the longest vertical
    /// and horizontal lines (axes and grid lines span it).
    pub fn plot_area(&self) -> (f64, f64, f64, f64) {
        let two: Vec<&Stroke> = self
            .strokes
            .iter()
            .filter(|s| s.points.len() == 2)
            .collect();
        let vertical = two.iter().filter(|s| s.points[0].0 == s.points[1].0);
        let horizontal = two.iter().filter(|s| s.points[0].1 == s.points[1].1);
        let longest = |it: &mut dyn Iterator<Item = &&Stroke>, axis: usize| {
            it.map(|s| {
                let (a, b) = if axis == 0 {
                    (s.points[0].0, s.points[1].0)
                } else {
                    (s.points[0].1, s.points[1].1)
                };
                (a.min(b), a.max(b))
            })
            .max_by(|p, q| (p.1 - p.0).total_cmp(&(q.1 - q.0)))
            .unwrap()
        };
        let (y0, y1) = longest(&mut vertical.into_iter(), 1);
        let (x0, x1) = longest(&mut horizontal.into_iter(), 0);
        (x0, y0, x1, y1)
    }

    /// The sample strokes of the legend entry `label`: strokes entirely in the
    /// 50 px left of its text, at its height.
    pub fn legend_sample(&self, label: &str) -> Vec<&Stroke> {
        let t = self
            .texts
            .iter()
            .find(|t| t.text == label)
            .unwrap_or_else(|| panic!("no legend entry {label:?}"));
        let (_, cy) = t.centre();
        self.strokes
            .iter()
            .filter(|s| {
                s.points
                    .iter()
                    .all(|&(x, y)| x < t.x0 && x > t.x0 - 50.0 && (y - cy).abs() <= 4.0)
            })
            .collect()
    }

    /// Circles in the 50 px left of the text `label`, at its height.
    pub fn legend_circles(&self, label: &str) -> usize {
        let Some(t) = self.texts.iter().find(|t| t.text == label) else {
            return 0;
        };
        let (_, cy) = t.centre();
        self.circles
            .iter()
            .filter(|c| c.x < t.x0 && c.x > t.x0 - 50.0 && (c.y - cy).abs() <= 4.0)
            .count()
    }

    /// Texts that parse as numbers, e.g. tick labels.
    pub fn numbers(&self) -> Vec<(&TextBox, f64)> {
        self.texts
            .iter()
            .filter_map(|t| Some((t, t.text.parse::<f64>().ok()?)))
            .collect()
    }
}

/// Hue of a colour, degrees in [0, 360).
pub fn hue((r, g, b): (u8, u8, u8)) -> f64 {
    let (r, g, b) = (f64::from(r), f64::from(g), f64::from(b));
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    if max == min {
        return 0.0;
    }
    let d = max - min;
    let h = if max == r {
        ((g - b) / d).rem_euclid(6.0)
    } else if max == g {
        (b - r) / d + 2.0
    } else {
        (r - g) / d + 4.0
    };
    60.0 * h
}

/// Dark pixels (every channel < 110) of a PNG within `band` pixels of its
/// edges, as (x, y); text and lines drawn too close to the picture's border.
pub fn dark_pixels_near_edges(png: &Path, band: u32) -> Vec<(u32, u32)> {
    let img = image::open(png)
        .unwrap_or_else(|e| panic!("{}: {e}", png.display()))
        .to_rgb8();
    let (w, h) = img.dimensions();
    img.enumerate_pixels()
        .filter(|(x, y, _)| *x < band || *y < band || *x >= w - band || *y >= h - band)
        .filter(|(_, _, p)| p.0.iter().all(|&c| c < 110))
        .map(|(x, y, _)| (x, y))
        .collect()
}

/// The texts of a chart that break the label style: units in parentheses
/// instead of brackets, or dotted parameter names.
pub fn label_style_faults(svg: &Svg) -> Vec<String> {
    svg.texts
        .iter()
        .map(|t| &t.text)
        .filter(|t| {
            ["(rpm)", "(Hz)", "(dB", "(N·m)", "(µm", "(mm)"]
                .iter()
                .any(|u| t.contains(u))
                || t.contains("operating.")
                || t.contains("_rpm")
                || t.contains("_nm")
        })
        .cloned()
        .collect()
}

/// Every chart's frame: the label style (units in brackets, human names) and
/// nothing dark within 6 px of the PNG's edges (titles and labels clear of
/// the border).
pub fn check_frame(svg_path: &Path) {
    let svg = Svg::read(svg_path);
    let faults = label_style_faults(&svg);
    assert!(faults.is_empty(), "{}: {faults:?}", svg_path.display());
    let png = svg_path.with_extension("png");
    let near = dark_pixels_near_edges(&png, 6);
    assert!(
        near.is_empty(),
        "{}: {} dark pixels within 6 px of the edges, e.g. {:?}",
        png.display(),
        near.len(),
        &near[..near.len().min(5)]
    );
}

/// Share of the plotting area's height that the data span: polylines of at
/// least `min_points` points and circles (data marks) inside the area.
pub fn y_fill(svg: &Svg, min_points: usize) -> f64 {
    let (x0, y0, x1, y1) = svg.plot_area();
    let inside = |c: &&CircleEl| (x0..=x1).contains(&c.x) && (y0..=y1).contains(&c.y);
    let ys: Vec<f64> = svg
        .strokes
        .iter()
        .filter(|s| s.points.len() >= min_points)
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(svg.circles.iter().filter(inside).map(|c| c.y))
        .collect();
    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (hi - lo) / (y1 - y0)
}

/// Circular distance of two hues, degrees.
pub fn hue_distance(a: (u8, u8, u8), b: (u8, u8, u8)) -> f64 {
    let d = (hue(a) - hue(b)).abs();
    d.min(360.0 - d)
}

/// Collects every failed check of a chart test and fails once with all of
/// them, so that one run shows each fault.
#[derive(Default)]
pub struct Faults(Vec<String>);

impl Faults {
    pub fn check(&mut self, ok: bool, what: impl FnOnce() -> String) {
        if !ok {
            self.0.push(what());
        }
    }

    /// [`check_frame`] as a check.
    pub fn frame(&mut self, svg_path: &Path) {
        let r = std::panic::catch_unwind(|| check_frame(svg_path));
        if let Err(e) = r {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .unwrap_or_else(|| "frame check failed".into());
            self.0.push(msg);
        }
    }

    pub fn finish(self) {
        assert!(
            self.0.is_empty(),
            "{} faults:\n{}",
            self.0.len(),
            self.0.join("\n")
        );
    }
}

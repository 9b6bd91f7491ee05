//! Colours: the line palette, the sequential viridis map (levels) and a
//! diverging map centred on zero (signed differences).

use plotters::style::RGBColor;

/// Colour scale of a heat map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColourScale {
    /// Viridis from the lowest to the highest value (e.g. a level).
    Sequential,
    /// Blue (negative) – neutral grey-white (0) – red (positive), symmetric
    /// about 0 (e.g. a difference in dB).
    Diverging,
}

/// Distinguishable line colours (the "tab10" palette) as (r, g, b); index
/// `i` wraps after 10.
pub fn palette_rgb(i: usize) -> (u8, u8, u8) {
    const C: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    C[i % C.len()]
}

/// [`palette_rgb`] as a plotters colour.
pub(crate) fn palette(i: usize) -> RGBColor {
    let (r, g, b) = palette_rgb(i);
    RGBColor(r, g, b)
}

/// Linear interpolation between evenly spaced anchors at t ∈ [0, 1] (clamped;
/// non-finite t is 0).
fn interpolate(anchors: &[(f64, f64, f64)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (anchors.len() - 1) as f64;
    let i = (s.floor() as usize).min(anchors.len() - 2);
    let f = s - i as f64;
    let (a, b) = (anchors[i], anchors[i + 1]);
    let mix = |a: f64, b: f64| (a + f * (b - a)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The viridis colour map at t ∈ [0, 1] (clamped), linear between 9 anchors.
pub(crate) fn viridis(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 9] = [
        (68.0, 1.0, 84.0),
        (71.0, 44.0, 122.0),
        (59.0, 81.0, 139.0),
        (44.0, 113.0, 142.0),
        (33.0, 144.0, 141.0),
        (39.0, 173.0, 129.0),
        (92.0, 200.0, 99.0),
        (170.0, 220.0, 50.0),
        (253.0, 231.0, 37.0),
    ];
    interpolate(&A, t)
}

/// A blue–white–red map at t ∈ [0, 1] (clamped): 0.5 is the neutral
/// (247, 247, 247), below it blue, above it red (ColorBrewer RdBu anchors).
pub(crate) fn diverging(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 7] = [
        (33.0, 102.0, 172.0),
        (103.0, 169.0, 207.0),
        (209.0, 229.0, 240.0),
        (247.0, 247.0, 247.0),
        (253.0, 219.0, 199.0),
        (239.0, 138.0, 98.0),
        (178.0, 24.0, 43.0),
    ];
    interpolate(&A, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diverging_map_is_neutral_at_its_centre_and_blue_below_red_above() {
        assert_eq!(diverging(0.5), RGBColor(247, 247, 247));
        let (lo, hi) = (diverging(0.1), diverging(0.9));
        assert!(lo.2 > lo.0 && hi.0 > hi.2);
    }
}

//! Charts of `gearnoise validate --plots DIR`: for each check, the thesis's
//! values (hollow circles), the model's (a line through the rows) and the
//! band of model values the row's tolerance accepts (dashed), against the row
//! number of the check's table. A check whose rows have different units (the
//! undulation placement: µm, dB and harmonic indices) gets one chart per unit.

use std::path::{Path, PathBuf};

use super::{Check, Report};
use crate::error::Result;
use crate::plots::{LineChart, Series, Style};

/// One chart written for a check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckPlot {
    /// Index of the check in [`Report::checks`].
    pub check: usize,
    /// File name of the SVG inside DIR, e.g. `04-dynamic-transmission-error-6dof.svg`.
    pub svg_name: String,
    /// What the chart shows, for the image's alternative text.
    pub caption: String,
}

/// The unit in the trailing brackets of a row's quantity ("ξ, ω̄ = 1 [µm]" → "µm").
fn quantity_unit(quantity: &str) -> Option<&str> {
    let open = quantity.rfind('[')?;
    quantity[open + 1..].strip_suffix(']')
}

/// Lower-case ASCII words joined by '-', at most 48 characters.
fn slug(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        let c = match c {
            'µ' => 'u',
            'Γ' => 'g',
            'μ' => 'm',
            c => c,
        };
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    let mut out: String = out.trim_end_matches('-').chars().take(48).collect();
    while out.ends_with('-') {
        out.pop();
    }
    out
}

/// The rows of `check` grouped by their unit, in order of first appearance:
/// (unit, 1-based row numbers).
fn unit_groups(check: &Check) -> Vec<(Option<&str>, Vec<usize>)> {
    let mut groups: Vec<(Option<&str>, Vec<usize>)> = Vec::new();
    for (i, r) in check.rows.iter().enumerate() {
        let unit = quantity_unit(&r.quantity);
        match groups.iter_mut().find(|(u, _)| *u == unit) {
            Some((_, rows)) => rows.push(i + 1),
            None => groups.push((unit, vec![i + 1])),
        }
    }
    groups
}

/// Draw one check's rows `numbers` (1-based) as `<stem>.svg` and `.png`.
fn draw(check: &Check, unit: Option<&str>, numbers: &[usize], stem: &Path) -> Result<()> {
    let at = |n: usize| &check.rows[n - 1];
    let x = |n: usize| n as f64;
    let thesis = numbers.iter().map(|&n| (x(n), at(n).thesis)).collect();
    let model = numbers.iter().map(|&n| (x(n), at(n).model)).collect();
    // Both edges of the band as one dashed series, broken between them.
    let mut band: Vec<(f64, f64)> = numbers.iter().map(|&n| (x(n), at(n).accepted.1)).collect();
    band.push((f64::NAN, f64::NAN));
    band.extend(numbers.iter().map(|&n| (x(n), at(n).accepted.0)));
    let y_label = match unit {
        Some(u) => format!("thesis and model [{u}]"),
        None => "thesis and model (harmonic index)".to_string(),
    };
    LineChart::new(check.title, "row of the table", &y_label)
        .line(
            Series::new("accepted by the tolerance", band),
            Style {
                hue: None,
                dashed: true,
                width: 1,
                opacity: 1.0,
            },
        )
        .line(Series::new("model (defaults)", model), Style::solid(0))
        .points(Series::new("thesis", thesis), Some(1))
        .x_ticks(numbers.iter().map(|&n| x(n)).collect())
        .x_padding(0.08)
        .render(stem)?;
    Ok(())
}

/// Write every check's charts into `dir` (SVG and PNG, created if missing);
/// returns what was written, in report order.
pub fn write(report: &Report, dir: &Path) -> Result<Vec<CheckPlot>> {
    let mut out = Vec::new();
    for (i, check) in report.checks.iter().enumerate() {
        let groups = unit_groups(check);
        let split = groups.len() > 1;
        for (unit, numbers) in &groups {
            let mut name = format!("{:02}-{}", i + 1, slug(check.title));
            let mut caption = format!("{}: thesis and model", check.title);
            if split {
                name.push('-');
                name.push_str(&unit.map_or_else(|| "index".to_string(), slug));
                caption.push_str(&format!(" ({} rows)", unit.unwrap_or("harmonic index")));
            }
            let stem: PathBuf = dir.join(&name);
            draw(check, *unit, numbers, &stem)?;
            out.push(CheckPlot {
                check: i,
                svg_name: format!("{name}.svg"),
                caption,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_and_slugs() {
        assert_eq!(quantity_unit("ξ, ω̄ = 1 [µm]"), Some("µm"));
        assert_eq!(quantity_unit("harmonic N = 1: placement"), None);
        assert_eq!(
            slug("Friction trend: doubling μ_o (0.04 → 0.08)"),
            "friction-trend-doubling-m-o-0-04-0-08"
        );
        assert_eq!(slug("µm"), "um");
        assert!(slug(&"a b ".repeat(40)).len() <= 48);
        assert!(!slug(&"ab ".repeat(40)).ends_with('-'));
    }
}

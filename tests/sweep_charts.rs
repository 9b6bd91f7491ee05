//! What a person sees in the charts of `gearnoise sweep --plots`, read back
//! from the drawn SVG and PNG.

#[path = "common/svg.rs"]
mod svg;

#[allow(dead_code)]
#[path = "common/cli.rs"]
mod cli;

/// The charts of a speed sweep read at a glance: the Campbell diagram's
/// natural-frequency labels (629.8/739.0/954.1/1215.5 Hz among them) do not
/// overlap, its legend shows the natural frequencies dashed and the crossing
/// circles; the waterfall says "+10 dB per speed step", has whole-number
/// harmonic ticks, rpm labels that do not overlap, one colour per speed and
/// even speed steps; every chart labels units as `[unit]` with human names
/// and keeps clear of the border.
#[test]
fn speed_sweep_charts_read_cleanly() {
    use svg::{Faults, Svg};
    let mut f = Faults::default();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    cli::succeeded(&[
        "sweep",
        "--over",
        "operating.speed_rpm=1000:3300:100",
        "--plots",
        d.to_str().unwrap(),
    ]);
    for stem in [
        "campbell",
        "waterfall_l_px",
        "waterfall_l_py",
        "l_px",
        "l_py",
    ] {
        f.frame(&d.join(format!("{stem}.svg")));
    }

    let campbell = Svg::read(&d.join("campbell.svg"));
    let labels: Vec<_> = campbell
        .texts
        .iter()
        .filter(|t| t.text.ends_with(" Hz") && t.text[..t.text.len() - 3].parse::<f64>().is_ok())
        .collect();
    for hz in ["629.8 Hz", "739 Hz", "954.1 Hz", "1215.5 Hz"] {
        assert!(labels.iter().any(|t| t.text == hz), "no label {hz}");
    }
    for a in &labels {
        for b in campbell.texts.iter().filter(|b| !std::ptr::eq(*b, *a)) {
            f.check(!a.overlaps(b), || {
                format!("campbell: {:?} overlaps {:?}", a.text, b.text)
            });
        }
    }
    // Each label sits on a pale box drawn after the lines (not struck through).
    for t in &labels {
        let boxed = campbell.rects.iter().any(|r| {
            r.fill == Some((255, 255, 255))
                && r.h < 40.0
                && r.x <= t.x1 - 4.0
                && r.x + r.w >= t.x1
                && r.y <= t.y1 - 4.0
                && r.y + r.h >= t.y1
        });
        f.check(boxed, || {
            format!("campbell: {:?} has no background", t.text)
        });
    }
    let natural = campbell
        .texts
        .iter()
        .find(|t| t.text.starts_with("natural frequenc"))
        .expect("a legend entry for the natural frequencies");
    let sample = campbell.legend_sample(&natural.text);
    f.check(sample.len() >= 2, || {
        format!("campbell: the natural frequencies' legend sample is solid: {sample:?}")
    });
    let crossing = campbell.texts.iter().find(|t| t.text.contains("crossing"));
    f.check(
        crossing.is_some_and(|t| campbell.legend_circles(&t.text) == 1),
        || "campbell: no legend entry for the crossing circles".into(),
    );

    let fall = Svg::read(&d.join("waterfall_l_px.svg"));
    let y_label = fall.texts.iter().find(|t| t.rotated).expect("a y label");
    f.check(y_label.text.contains("+10 dB per speed step"), || {
        format!("waterfall: y label {:?}", y_label.text)
    });
    let (_, _, _, bottom) = fall.plot_area();
    let x_ticks: Vec<f64> = fall
        .numbers()
        .iter()
        .filter(|(t, _)| t.anchor == "middle" && t.y0 >= bottom)
        .map(|&(_, v)| v)
        .collect();
    f.check(
        x_ticks.len() >= 3 && x_ticks.iter().all(|v| v.fract() == 0.0),
        || format!("waterfall: harmonic ticks {x_ticks:?}"),
    );
    let rpm: Vec<_> = fall
        .texts
        .iter()
        .filter(|t| t.text.ends_with(" rpm"))
        .collect();
    for (i, a) in rpm.iter().enumerate() {
        for b in &rpm[i + 1..] {
            f.check(!a.overlaps(b), || {
                format!("waterfall: {:?} overlaps {:?}", a.text, b.text)
            });
        }
    }
    let mut speeds: Vec<f64> = rpm
        .iter()
        .map(|t| t.text.trim_end_matches(" rpm").parse().unwrap())
        .collect();
    speeds.sort_by(f64::total_cmp);
    let steps: Vec<f64> = speeds.windows(2).map(|w| w[1] - w[0]).collect();
    f.check(
        steps.len() >= 5 && steps.iter().all(|s| *s == steps[0]),
        || format!("waterfall: uneven speed steps {speeds:?}"),
    );
    let mut colours: Vec<(u8, u8, u8)> = fall
        .strokes
        .iter()
        .filter(|s| s.points.len() >= 5)
        .map(|s| s.rgb)
        .collect();
    let lines = colours.len();
    colours.sort();
    colours.dedup();
    f.check(lines == speeds.len() && colours.len() == lines, || {
        format!("waterfall: {} colours for {lines} spectra", colours.len())
    });
    f.finish();
}

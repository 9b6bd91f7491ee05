//! Plots: real SVG and PNG files, rendered with the bundled font only.
//!
//! Run as `env -u FONTCONFIG_FILE cargo test --release --test plots`: nothing
//! here or in the crate reads fontconfig or `/usr/share/fonts`.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use gearnoise::plots::{
    campbell, heat_map, line_chart, line_chart_marked, waterfall, Marker, RpmSpectrum, Series, SIZE,
};
use gearnoise::Error;

/// Checks the PNG signature, the IHDR size and that the picture has content:
/// several colours, some non-white area and dark (text) pixels in the title band.
fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    assert_eq!((be(&bytes[16..20]), be(&bytes[20..24])), SIZE);
    let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), SIZE);
    let colours: HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(colours.len() > 8, "{} colours only", colours.len());
    let non_white = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    let total = (SIZE.0 * SIZE.1) as usize;
    assert!(
        non_white * 100 > total,
        "{non_white} non-white pixels of {total}"
    );
    let dark_title = (0..SIZE.0)
        .flat_map(|x| (0..45).map(move |y| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c < 110))
        .count();
    assert!(
        dark_title > 200,
        "title band has {dark_title} dark pixels: no text drawn?"
    );
}

/// Checks the SVG is well-formed XML with an `<svg>` root and the title as text.
fn check_svg(path: &Path, title: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not well-formed XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    assert!(
        texts.iter().any(|t| t.trim() == title),
        "no title {title:?} in {texts:?}"
    );
}

fn check_outputs(written: &[PathBuf], stem: &Path, title: &str) {
    let svg = PathBuf::from(format!("{}.svg", stem.display()));
    let png = PathBuf::from(format!("{}.png", stem.display()));
    assert_eq!(written, [svg.clone(), png.clone()]);
    check_svg(&svg, title);
    check_png(&png);
}

#[test]
fn line_chart_writes_svg_and_png_and_skips_non_finite_points() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("nested/spectrum.v1");
    let title = "SPL at the mesh harmonics & <Γ_x>";
    let lx: Vec<(f64, f64)> = (1..=5).map(|n| (n as f64, 80.0 - 3.0 * n as f64)).collect();
    let mut ly: Vec<(f64, f64)> = (1..=5).map(|n| (n as f64, 70.0 + n as f64)).collect();
    ly[2].1 = f64::NEG_INFINITY;
    ly.push((f64::NAN, 1.0e9));
    let series = [
        Series::new("L_px", lx),
        Series::new("L_py", ly),
        Series::new("silent", vec![(1.0, f64::NEG_INFINITY)]),
    ];
    let written = line_chart(&stem, title, "harmonic n", "SPL (dB re 20 µPa)", &series).unwrap();
    check_outputs(&written, &stem, title);
    let svg = std::fs::read_to_string(&written[0]).unwrap();
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite value leaked"
    );
    assert!(svg.contains("L_py") && svg.contains("SPL (dB re 20 µPa)"));
}

#[test]
fn line_chart_with_no_finite_points_still_renders() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("empty");
    let written = line_chart(&stem, "Nothing to show", "x", "y", &[]).unwrap();
    check_svg(&written[0], "Nothing to show");
    assert!(written[1].is_file());
}

#[test]
fn heat_map_writes_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("heat");
    let title = "L_max over speed and torque";
    let mut cells = Vec::new();
    for &rpm in &[2044.0, 2604.0, 3857.0, 4875.0] {
        for &t in &[22.6, 45.2, 90.4] {
            cells.push((rpm, t, 70.0 + 20.0 * (t / 22.6f64).log10() + rpm / 500.0));
        }
    }
    cells.push((3000.0, 45.2, f64::NAN));
    let written = heat_map(
        &stem,
        title,
        "pinion speed (rpm)",
        "torque (N·m)",
        &cells,
        "L_max (dB re 20 µPa)",
    )
    .unwrap();
    check_outputs(&written, &stem, title);
}

#[test]
fn waterfall_writes_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("waterfall");
    let title = "SPL spectra by speed";
    let spectra: Vec<RpmSpectrum> = [4875.0, 2044.0, 3857.0, 2604.0]
        .iter()
        .map(|&rpm| RpmSpectrum {
            rpm,
            points: (1..=8)
                .map(|n| (n as f64, 85.0 - 4.0 * n as f64 + rpm / 1000.0))
                .collect(),
        })
        .collect();
    let written = waterfall(
        &stem,
        title,
        "harmonic order n",
        "SPL (dB re 20 µPa)",
        &spectra,
        20.0,
    )
    .unwrap();
    check_outputs(&written, &stem, title);
    let svg = std::fs::read_to_string(&written[0]).unwrap();
    assert!(svg.contains("2044 rpm") && svg.contains("4875 rpm"));
    assert!(waterfall(&stem, title, "x", "y", &spectra, f64::NAN).is_err());
}

#[test]
fn campbell_writes_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("campbell");
    let title = "Campbell diagram, NASA Glenn pair";
    let naturals = [0.0, 3100.0, 5200.0, 8900.0, f64::NAN];
    let written = campbell(&stem, title, (0.0, 6000.0), 3, 28, &naturals).unwrap();
    check_outputs(&written, &stem, title);
    let svg = std::fs::read_to_string(&written[0]).unwrap();
    assert!(svg.contains("5200 Hz") && !svg.contains(">0 Hz"));

    for bad in [(6000.0, 1000.0), (f64::NAN, 1.0), (-1.0, 10.0)] {
        assert!(matches!(
            campbell(&stem, title, bad, 3, 28, &naturals),
            Err(Error::InvalidParameter { .. })
        ));
    }
    assert!(campbell(&stem, title, (0.0, 1.0), 0, 28, &naturals).is_err());
}

#[test]
fn unwritable_destination_is_a_plot_file_error() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let e = line_chart(blocker.join("chart"), "t", "x", "y", &[]).unwrap_err();
    match e {
        Error::File { name, .. } => assert_eq!(name, "--plot"),
        other => panic!("expected a file error, got {other:?}"),
    }
}

#[test]
fn no_system_font_machinery_is_linked() {
    // plotters' `ttf` feature pulls font-kit, which reads fontconfig and the
    // system font folders; the bundled-font `ab_glyph` path must be the only one.
    let lock =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock")).unwrap();
    for banned in ["font-kit", "yeslogic-fontconfig-sys", "servo-fontconfig"] {
        assert!(
            !lock.contains(&format!("name = \"{banned}\"")),
            "{banned} is in Cargo.lock"
        );
    }
}

/// The legend (upper right) never covers a line: five lines that all rise to
/// their maximum at the right edge, as SPL does over a run-up, stay below it.
#[test]
fn the_legend_sits_above_the_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let series: Vec<Series> = (0..5)
        .map(|i| Series {
            name: format!("harmonic {}", i + 1),
            points: (0..=100)
                .map(|k| {
                    (
                        1000.0 + 40.0 * k as f64,
                        90.0 + 0.5 * k as f64 - 3.0 * i as f64,
                    )
                })
                .collect(),
        })
        .collect();
    let written = line_chart(tmp.path().join("c"), "t", "rpm", "dB", &series).unwrap();
    let svg = std::fs::read_to_string(&written[0]).unwrap();
    let attr = |tag: &str, name: &str| -> f64 {
        let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[at..].split('"').next().unwrap().parse().unwrap()
    };
    let legend = svg
        .split('<')
        .find(|t| t.starts_with("rect") && t.contains("opacity=\"0.85\""))
        .expect("a legend box");
    let (x0, y0) = (attr(legend, "x"), attr(legend, "y"));
    let (x1, y1) = (x0 + attr(legend, "width"), y0 + attr(legend, "height"));
    let mut points = 0;
    for line in svg
        .split('<')
        .filter(|t| t.starts_with("polyline") && t.contains("stroke-width=\"2\""))
    {
        let list = line
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        // (A legend entry's own sample line has two points.)
        if list.split_whitespace().count() <= 2 {
            continue;
        }
        for p in list.split_whitespace() {
            let (x, y) = p.split_once(',').unwrap();
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!(
                !(x0..=x1).contains(&x) || !(y0..=y1).contains(&y),
                "({x}, {y}) under the legend {x0}..{x1} × {y0}..{y1}"
            );
            points += 1;
        }
    }
    assert!(points >= 5 * 100, "{points} line points");
}

/// Markers label events on the x axis (the demo's torque steps and surface
/// change): a marker inside the data's x range is drawn with its label, one
/// outside it is not.
#[test]
fn markers_label_events_inside_the_x_range() {
    let tmp = tempfile::tempdir().unwrap();
    let series = [Series::new(
        "a",
        (0..=10).map(|k| (k as f64, k as f64)).collect(),
    )];
    let markers = [
        Marker {
            x: 4.0,
            label: "45.2 N·m".into(),
        },
        Marker {
            x: 40.0,
            label: "beyond".into(),
        },
    ];
    let written =
        line_chart_marked(tmp.path().join("m"), "t", "x", "y", &series, &markers).unwrap();
    let svg = std::fs::read_to_string(&written[0]).unwrap();
    assert!(svg.contains("45.2 N·m"), "the marker's label");
    assert!(!svg.contains("beyond"), "a marker outside the x range");
    let plain = line_chart(tmp.path().join("p"), "t", "x", "y", &series).unwrap();
    let plain = std::fs::read_to_string(&plain[0]).unwrap();
    assert!(
        svg.matches("<line").count() + svg.matches("<polyline").count()
            > plain.matches("<line").count() + plain.matches("<polyline").count()
    );
}

#[path = "common/svg.rs"]
mod svg;

#[allow(dead_code)]
#[path = "common/cli.rs"]
mod cli;

/// `compare bags/compare_demo --plots DIR --json`: the report and the folder.
fn compare_plots() -> (serde_json::Value, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let args = format!(
        "compare bags/compare_demo --measured /rig/accel_pinion:data --unit g \
         --sample-rate 25600 --json --plots {}",
        dir.path().display()
    );
    let out = cli::succeeded(&args.split_whitespace().collect::<Vec<_>>());
    (serde_json::from_slice(&out.stdout).unwrap(), dir)
}

/// The comparison's charts: the order tracks pair measured and predicted of
/// one harmonic by hue (solid and wider under dashed, so both show where they
/// agree), fill the y axis and say rms; the order spectrum's last mesh order
/// is inside the frame; the difference map is diverging about 0 dB, has whole
/// harmonic ticks and cells on the reported speed bins; every chart keeps its
/// text clear of the border and labels units as `[unit]`.
#[test]
fn compare_charts_read_as_the_report_says() {
    use svg::{hue_distance, y_fill, Faults, Svg};
    let mut f = Faults::default();
    let (report, dir) = compare_plots();
    for stem in ["order_tracks", "order_spectrum", "difference_map"] {
        f.frame(&dir.path().join(format!("{stem}.svg")));
    }

    let tracks = Svg::read(&dir.path().join("order_tracks.svg"));
    let harmonics = report["harmonic_count"].as_u64().unwrap();
    for n in 1..=harmonics {
        let m = tracks.legend_sample(&format!("H{n} measured"));
        let p = tracks.legend_sample(&format!("H{n} predicted"));
        f.check(m.len() == 1 && p.len() >= 2, || {
            format!("H{n}: measured not solid or predicted not dashed: {m:?} {p:?}")
        });
        if let (Some(m), Some(p)) = (m.first(), p.first()) {
            let d = hue_distance(m.rgb, p.rgb);
            f.check(d < 8.0, || {
                format!("H{n}: hues {:?} and {:?} differ by {d:.0}°", m.rgb, p.rgb)
            });
            f.check(m.width > p.width, || {
                format!(
                    "H{n}: measured {} px hidden under predicted {} px",
                    m.width, p.width
                )
            });
        }
    }
    // Legend rows paired (Hn predicted right below Hn measured) and every
    // wide measured line drawn before (under) the dashes of the predicted.
    let legend: Vec<&str> = tracks
        .texts
        .iter()
        .filter(|t| t.text.starts_with('H') && t.text.contains(" m") | t.text.contains(" p"))
        .map(|t| t.text.as_str())
        .collect();
    let paired: Vec<String> = (1..=harmonics)
        .flat_map(|n| [format!("H{n} measured"), format!("H{n} predicted")])
        .collect();
    f.check(legend == paired, || {
        format!("order tracks: legend rows {legend:?}")
    });
    let (tx0, ty0, tx1, ty1) = tracks.plot_area();
    let inside = |s: &svg::Stroke| {
        s.points
            .iter()
            .all(|&(x, y)| (tx0..=tx1).contains(&x) && (ty0..=ty1).contains(&y))
    };
    let last_wide = tracks
        .strokes
        .iter()
        .rposition(|s| s.width >= 4.0 && s.points.len() > 2 && inside(s));
    let first_dash = tracks
        .strokes
        .iter()
        .position(|s| s.width == 2.0 && s.points.len() == 2 && inside(s));
    f.check(
        matches!((last_wide, first_dash), (Some(w), Some(d)) if w < d),
        || format!("order tracks: a measured line drawn over the predicted ({last_wide:?}, {first_dash:?})"),
    );
    let fill = y_fill(&tracks, 3);
    f.check(fill > 0.8, || {
        format!("order tracks span {:.0} % of the y axis", 100.0 * fill)
    });
    let y_label = tracks.texts.iter().find(|t| t.rotated).expect("a y label");
    f.check(y_label.text.contains("rms"), || {
        format!("y label {:?} does not say rms", y_label.text)
    });

    let spectrum = Svg::read(&dir.path().join("order_spectrum.svg"));
    let (_, _, right, _) = spectrum.plot_area();
    let last = spectrum
        .strokes
        .iter()
        .filter(|s| s.points.len() > 20)
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(f64::NEG_INFINITY, f64::max);
    f.check(last < right - 10.0, || {
        format!("order spectrum: last order at x = {last}, frame at {right}")
    });

    let map = Svg::read(&dir.path().join("difference_map.svg"));
    let title = map.text("Measured").expect("the title");
    f.check(title.y0 >= 8.0, || {
        format!("difference map: title top at {} px", title.y0)
    });
    let (x0, y0, x1, y1) = map.plot_area();
    let numbers = map.numbers();
    let harmonic_ticks: Vec<f64> = numbers
        .iter()
        .filter(|(t, _)| t.anchor == "end" && t.x1 <= x0 + 2.0)
        .map(|&(_, v)| v)
        .collect();
    f.check(
        !harmonic_ticks.is_empty() && harmonic_ticks.iter().all(|v| v.fract() == 0.0),
        || format!("difference map: harmonic ticks {harmonic_ticks:?}"),
    );
    // Colour bar: the slice at 0 dB (from its tick labels) is neutral.
    let bar_ticks: Vec<(f64, f64)> = numbers
        .iter()
        .filter(|(t, _)| t.x0 > x1 + 20.0)
        .map(|(t, v)| (*v, t.centre().1))
        .collect();
    assert!(bar_ticks.len() >= 2, "{bar_ticks:?}");
    let (a, b) = (bar_ticks[0], bar_ticks[bar_ticks.len() - 1]);
    let zero_y = a.1 + (0.0 - a.0) * (b.1 - a.1) / (b.0 - a.0);
    let slice = map
        .rects
        .iter()
        .filter(|r| r.x > x1 + 20.0 && r.fill.is_some())
        .find(|r| (r.y..=r.y + r.h).contains(&zero_y));
    let neutral = slice
        .and_then(|s| s.fill)
        .is_some_and(|(r, g, b)| r.max(g).max(b) - r.min(g).min(b) < 12 && r.min(g).min(b) > 225);
    f.check(neutral, || {
        format!(
            "difference map: 0 dB is drawn as {:?}",
            slice.map(|s| s.fill)
        )
    });
    // Cells: their left and right edges are speed-bin edges of the report.
    let x_ticks: Vec<(f64, f64)> = numbers
        .iter()
        .filter(|(t, _)| t.anchor == "middle" && t.y0 >= y1)
        .map(|(t, v)| (t.centre().0, *v))
        .collect();
    let ((p0, v0), (p1, v1)) = (x_ticks[0], x_ticks[x_ticks.len() - 1]);
    let rpm = |px: f64| v0 + (px - p0) * (v1 - v0) / (p1 - p0);
    let width = report["bins"]["speed_rpm"].as_f64().unwrap();
    let edges: Vec<f64> = report["segments"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| {
            [
                s["speed_rpm"][0].as_f64().unwrap(),
                s["speed_rpm"][1].as_f64().unwrap(),
            ]
        })
        .collect();
    let cells: Vec<_> = map
        .rects
        .iter()
        .filter(|r| {
            r.x >= x0 - 1.0 && r.x + r.w <= x1 + 1.0 && r.y >= y0 - 1.0 && r.y + r.h <= y1 + 1.0
        })
        .filter(|r| r.fill.is_some_and(|f| f != (255, 255, 255)) && r.w > 2.0)
        .collect();
    assert!(!cells.is_empty());
    let off: Vec<f64> = cells
        .iter()
        .flat_map(|c| [c.x, c.x + c.w])
        .map(rpm)
        .filter(|v| !edges.iter().any(|e| (e - v).abs() < 0.03 * width))
        .collect();
    f.check(off.is_empty(), || {
        format!("difference map: cell edges at {off:.0?} rpm are not bin edges of {edges:?}")
    });
    f.finish();
}

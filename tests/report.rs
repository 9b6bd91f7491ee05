//! `gearnoise report BAG`: the HTML page of a recorded run, rendered in headless Chromium
//! (the Debian package, installed by `.ci/run`; missing, these tests fail) inside a network
//! namespace with only loopback. Two checks per page: a screenshot by `--screenshot` (its
//! PNG's size and that it is not blank) and a load over the DevTools protocol on a pipe
//! (tests/python/chromium_page.py), which lists every request, failed or blocked load,
//! log entry and broken image; the negative cases show that it sees a missing file and a
//! blocked remote image. Plus content checks on the HTML and the error contract.

mod common;

use std::path::{Path, PathBuf};

use common::cli::{rejected, succeeded};
use common::netns::NetNs;
use serde_json::Value;

const CHROMIUM: &str = "/usr/bin/chromium";
/// Screenshot window, px.
const WINDOW: (u32, u32) = (1600, 1000);

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn chromium() -> &'static str {
    assert!(
        Path::new(CHROMIUM).exists(),
        "{CHROMIUM} is missing: `.ci/run` installs the Debian package chromium \
         (apt-get install -y --no-install-recommends chromium)"
    );
    CHROMIUM
}

/// `gearnoise report BAG --out DIR/NAME.html [-- COMPARE…]`: the page and its path.
fn report(dir: &Path, name: &str, bag: &Path, compare: &[&str]) -> (String, PathBuf) {
    let out = dir.join(format!("{name}.html"));
    let mut args = vec![
        "report".to_string(),
        bag.display().to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    if !compare.is_empty() {
        args.push("--".into());
        args.extend(compare.iter().map(|s| s.to_string()));
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let stdout = String::from_utf8(succeeded(&args).stdout).unwrap();
    assert_eq!(stdout, format!("wrote {}\n", out.display()));
    (std::fs::read_to_string(&out).unwrap(), out)
}

fn url(path: &Path) -> String {
    format!("file://{}", path.canonicalize().unwrap().display())
}

/// What the page loaded, from tests/python/chromium_page.py in a fresh namespace.
fn load(page: &Path) -> Value {
    let ns = NetNs::new("report");
    let profile = tempfile::tempdir().unwrap();
    let script = repo("tests/python/chromium_page.py");
    let out = ns
        .command(
            "python3",
            &[
                script.to_str().unwrap(),
                chromium(),
                &url(page),
                profile.path().to_str().unwrap(),
            ],
        )
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "chromium_page.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Every resource the page asked for loaded, it asked for nothing but itself, and
/// nothing was logged: no failed or blocked load, no CSP report, no exception.
fn assert_loaded_cleanly(page: &Path, seen: &Value) {
    let empty = |key: &str| {
        assert_eq!(
            seen[key].as_array().map(Vec::len),
            Some(0),
            "{key} of {page:?}: {seen}"
        )
    };
    for key in [
        "failed",
        "log",
        "exceptions",
        "issues",
        "console",
        "broken_images",
    ] {
        empty(key);
    }
    assert_eq!(seen["requests"], serde_json::json!([url(page)]), "{seen}");
}

/// A screenshot of the page by `chromium --screenshot` at [`WINDOW`]; asserts its size
/// and that it is not blank (a fair share of non-white pixels, many colours).
fn screenshot(page: &Path, dir: &Path) {
    let ns = NetNs::new("shot");
    let profile = tempfile::tempdir().unwrap();
    let png = dir.join(format!(
        "{}.png",
        page.file_stem().unwrap().to_string_lossy()
    ));
    let out = ns
        .command(
            chromium(),
            &[
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                &format!("--user-data-dir={}", profile.path().display()),
                &format!("--screenshot={}", png.display()),
                &format!("--window-size={},{}", WINDOW.0, WINDOW.1),
                &url(page),
            ],
        )
        .output()
        .unwrap();
    assert!(
        out.status.success() && png.exists(),
        "chromium --screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), WINDOW, "{png:?}");
    let total = img.pixels().len();
    let inked = img
        .pixels()
        .filter(|p| p.0.iter().any(|&c| c < 200))
        .count();
    let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(
        inked * 50 > total && colours.len() > 50,
        "{png:?} looks blank: {inked} of {total} pixels inked, {} colours",
        colours.len()
    );
}

/// The HTML of the section `id`.
fn section<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html
        .find(&format!("<section id=\"{id}\">"))
        .unwrap_or_else(|| panic!("no section {id}"));
    let len = html[start..].find("</section>").unwrap();
    &html[start..start + len]
}

/// What every page holds: the sections, a CSP that allows no fetch, no URL at all.
fn assert_self_contained(html: &str) {
    for id in [
        "history",
        "levels",
        "campbell",
        "comparison",
        "parameters",
        "diagnostics",
    ] {
        section(html, id);
    }
    assert!(html.contains(
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'\">"
    ));
    for banned in ["http://", "https://", "<script", "<link", "@import", "url("] {
        assert!(!html.contains(banned), "the page holds {banned:?}");
    }
}

/// The 6DOF natural frequencies `gearnoise modes --json` lists (rigid-body mode left
/// out) and `analysis.harmonics`, both with the parameters recorded in `bag`.
fn naturals_and_harmonics(bag: &Path) -> (Vec<f64>, usize) {
    let yaml = tempfile::NamedTempFile::new().unwrap();
    let params =
        String::from_utf8(succeeded(&["params", "--bag", bag.to_str().unwrap()]).stdout).unwrap();
    std::fs::write(yaml.path(), &params).unwrap();
    let json: Value = serde_json::from_slice(
        &succeeded(&["modes", "--json", "--config", yaml.path().to_str().unwrap()]).stdout,
    )
    .unwrap();
    let naturals = json["lti_6dof_hz"].as_array().unwrap()[1..]
        .iter()
        .map(|f| f.as_f64().unwrap())
        .collect();
    let harmonics = params
        .lines()
        .skip_while(|l| l.trim() != "analysis:")
        .find_map(|l| l.trim().strip_prefix("harmonics: "))
        .and_then(|n| n.trim().parse().ok())
        .expect("analysis.harmonics in the recorded parameters");
    (naturals, harmonics)
}

#[test]
fn runup_report_renders_cleanly_with_the_run_its_crossings_and_no_comparison() {
    let dir = tempfile::tempdir().unwrap();
    let bag = repo("bags/runup");
    let (html, page) = report(dir.path(), "runup", &bag, &[]);
    assert_self_contained(&html);
    // The drive as recorded: 1000 → 5000 rpm, torque steps 22.6 / 45.2 / 90.4 N·m.
    let history = section(&html, "history");
    for v in [
        "22.60",
        "45.20",
        "90.40",
        "1000",
        "5000",
        "torque step",
        "pinion surface",
    ] {
        assert!(history.contains(v), "history lacks {v}");
    }
    // No harmonic reports in the bag: replayed, and said so.
    assert!(html.contains("replayed: the model run on the bag"));
    assert!(section(&html, "levels").contains("max L_px [dB]"));
    // Every crossing of a mesh harmonic with a 6DOF mode inside 1000–5000 rpm is listed
    // with its speed (z = 28), computed here from `gearnoise modes`; nothing else is.
    let campbell = section(&html, "campbell");
    let mut expected = 0;
    let (naturals, harmonics) = naturals_and_harmonics(&bag);
    for f in naturals {
        for n in 1..=harmonics {
            let rpm = 60.0 * f / (n as f64 * 28.0);
            if (1000.0..=5000.0).contains(&rpm) {
                let cell = format!("<td>{rpm:.0}</td>");
                assert!(
                    campbell.contains(&cell),
                    "no crossing at {cell} (f {f}, n {n})"
                );
                expected += 1;
            }
        }
    }
    assert!(expected >= 2, "the run-up should pass crossings");
    let table = &campbell[campbell.find("<table>").unwrap()..];
    assert_eq!(table.matches("<tr>").count(), expected + 1, "{table}");
    let comparison = section(&html, "comparison");
    assert!(comparison.contains("No comparison"), "{comparison}");
    assert!(comparison.contains("no measured stream"), "{comparison}");
    assert!(section(&html, "diagnostics").contains("rejected inputs: none"));
    let seen = load(&page);
    assert_loaded_cleanly(&page, &seen);
    assert!(seen["svgs"].as_u64().unwrap() >= 5, "{seen}");
    screenshot(&page, dir.path());
}

#[test]
fn replayed_levels_are_those_the_replay_recorded() {
    // bags/runup_replayed is `gearnoise replay bags/runup`: its recorded reports must
    // give the same level table as the report's own replay of bags/runup.
    let dir = tempfile::tempdir().unwrap();
    let (replayed, _) = report(dir.path(), "a", &repo("bags/runup"), &[]);
    let (recorded, _) = report(dir.path(), "b", &repo("bags/runup_replayed"), &[]);
    assert!(recorded.contains("levels recorded on <code>/gearnoise/harmonics</code>"));
    let table = |html: &str| {
        let s = section(html, "levels");
        s[s.find("<table>").expect("a level table")..].to_string()
    };
    assert_eq!(table(&replayed), table(&recorded));
}

#[test]
fn compare_demo_report_shows_what_compare_reports() {
    let dir = tempfile::tempdir().unwrap();
    let bag = repo("bags/compare_demo");
    let options = [
        "--measured",
        "/rig/accel_pinion:data",
        "--sample-rate",
        "25600",
        "--unit",
        "g",
    ];
    let (html, page) = report(dir.path(), "compare_demo", &bag, &options);
    assert_self_contained(&html);
    let mut args = vec!["compare", bag.to_str().unwrap()];
    args.extend(options);
    args.push("--json");
    let json: Value = serde_json::from_slice(&succeeded(&args).stdout).unwrap();
    let comparison = section(&html, "comparison");
    let rms = json["overall"]["rms_db_error"].as_f64().unwrap();
    assert!(
        comparison.contains(&format!("RMS dB error <b>{rms:.2} dB</b>")),
        "{comparison}"
    );
    for h in json["harmonics"].as_array().unwrap() {
        let d = h["difference_db"].as_f64().unwrap();
        assert!(
            comparison.contains(&format!("<td>{d:.2}</td>")),
            "no {d:.2}"
        );
    }
    assert!(comparison.contains("/rig/accel_pinion:data"));
    // The bag records the prediction's parameters: the changed ones are listed.
    let parameters = section(&html, "parameters");
    assert!(parameters.contains("<code>node.sample_rate_hz</code>"));
    assert!(parameters.contains("<code>25600.0</code>"), "{parameters}");
    let seen = load(&page);
    assert_loaded_cleanly(&page, &seen);
    assert!(seen["svgs"].as_u64().unwrap() >= 6, "{seen}");
    screenshot(&page, dir.path());
    // Without compare options the page lists the stream that could be compared.
    let (html, _) = report(dir.path(), "plain", &bag, &[]);
    let comparison = section(&html, "comparison");
    assert!(comparison.contains("No comparison"));
    assert!(
        comparison.contains("<code>/rig/accel_pinion</code>"),
        "{comparison}"
    );
}

#[test]
fn hostile_parameter_text_is_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("hostile");
    let hostile = "<script>alert(1)</script><img src=missing.png>&amp;";
    common::bags::with_edited_parameters(&repo("bags/runup"), &bag, |record| {
        record.insert("compare.measured_topic".into(), hostile.into());
    });
    let (html, page) = report(dir.path(), "hostile", &bag, &[]);
    assert_self_contained(&html);
    let parameters = section(&html, "parameters");
    assert!(
        parameters
            .contains("&lt;script&gt;alert(1)&lt;/script&gt;&lt;img src=missing.png&gt;&amp;amp;"),
        "{parameters}"
    );
    assert!(!html.contains("<img"), "an <img> got through");
    let seen = load(&page);
    assert_loaded_cleanly(&page, &seen);
    assert_eq!(seen["images"], 0, "{seen}");
}

#[test]
fn the_load_check_sees_a_missing_file_and_a_blocked_remote_image() {
    let dir = tempfile::tempdir().unwrap();
    // The runup page without its CSP, with one image of a missing file: reported.
    let (html, _) = report(dir.path(), "runup", &repo("bags/runup"), &[]);
    let csp = html
        .find("<meta http-equiv=\"Content-Security-Policy\"")
        .unwrap();
    let csp_end = csp + html[csp..].find('>').unwrap() + 1;
    let open = format!("{}{}", &html[..csp], &html[csp_end..]);
    let broken = dir.path().join("broken.html");
    std::fs::write(
        &broken,
        open.replacen("<main>", "<main><img src=\"missing.png\" alt=\"\">", 1),
    )
    .unwrap();
    let seen = load(&broken);
    assert_eq!(
        seen["failed"],
        serde_json::json!([{"error": "net::ERR_FILE_NOT_FOUND", "blocked": null}]),
        "not detected: {seen}"
    );
    assert_eq!(seen["broken_images"].as_array().unwrap().len(), 1, "{seen}");
    // The same page as it is: a local or remote image is blocked by its CSP (and the
    // namespace has no network anyway).
    // A remote image is blocked by the page's CSP (and the namespace has no network).
    let remote = dir.path().join("remote.html");
    std::fs::write(
        &remote,
        html.replacen(
            "<main>",
            "<main><img src=\"http://example.invalid/a.png\" alt=\"\">",
            1,
        ),
    )
    .unwrap();
    let seen = load(&remote);
    assert_eq!(
        seen["failed"],
        serde_json::json!([{"error": "", "blocked": "csp"}]),
        "not detected: {seen}"
    );
    assert!(
        seen["log"][0]
            .as_str()
            .unwrap()
            .contains("Content Security Policy"),
        "{seen}"
    );
    assert_eq!(seen["requests"].as_array().unwrap().len(), 2, "{seen}");
}

#[test]
fn missing_bags_bags_without_a_run_and_bad_compare_options_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.html");
    let out = out.to_str().unwrap();
    rejected(
        &["report", "/nonexistent/bag", "--out", out],
        &["/nonexistent/bag"],
    );
    // Only the surface profile left: no drive input, no harmonic reports.
    let empty = dir.path().join("no_drive");
    common::bags::edited_runup(
        &repo("bags/runup"),
        &empty,
        |s| s.to_owned(),
        |m| (!m.topic.type_name.ends_with("ShaftState")).then(|| m.data.clone()),
    );
    rejected(
        &["report", empty.to_str().unwrap(), "--out", out],
        &["nothing to report", "gearnoise_msgs/msg/ShaftState"],
    );
    let runup = repo("bags/runup");
    let runup = runup.to_str().unwrap();
    rejected(
        &[
            "report",
            runup,
            "--out",
            out,
            "--",
            "--measured",
            "/nope:data",
        ],
        &["/nope"],
    );
    rejected(
        &["report", runup, "--out", out, "--", "--bogus"],
        &["compare options", "--bogus"],
    );
    assert!(!Path::new(out).exists(), "a failed report left a page");
    // An unwritable output is an error naming --out.
    let bad = dir.path().join("no/such/dir/x.html");
    rejected(
        &["report", runup, "--out", bad.to_str().unwrap()],
        &["--out"],
    );
}

/// A bag as a node with live comparison records it, written here: a speed ramp, harmonic
/// reports, comparisons of known levels and diagnostics with hostile, oversized text.
fn node_bag(dir: &Path) -> PathBuf {
    use gearnoise::recording::{BagWriter, TopicSpec, WriterOptions};
    use gearnoise::ros::{
        ros2msg_schema, to_cdr_payload, DiagnosticArray, DiagnosticStatus, HarmonicComparison,
        HarmonicLevel, HarmonicSpl, Header, KeyValue, RosMessage, ShaftState, Time,
    };
    const T0: u64 = common::bags::T0;
    let bag = dir.join("node_bag");
    let mut w = BagWriter::create(&bag, WriterOptions::default()).unwrap();
    let mut topic = |name: &str, ty: gearnoise::ros::RosTypeName| {
        w.add_topic(&TopicSpec {
            topic: name.into(),
            type_name: ty.ros2_name(),
            schema_text: ros2msg_schema(&ty.ros2_name()).unwrap(),
            qos_profiles: common::bags::QOS.into(),
        })
        .unwrap()
    };
    let shaft = topic("/drive/shaft_state", ShaftState::TYPE);
    let spl = topic("/gearnoise/harmonics", HarmonicSpl::TYPE);
    let cmp = topic("/gearnoise/harmonic_comparison", HarmonicComparison::TYPE);
    let diag = topic("/diagnostics", DiagnosticArray::TYPE);
    let header = |t: u64| Header::new(Time::from_nanos(t as i64), "gearbox");
    for k in 0..=20u64 {
        let t = T0 + k * 50_000_000;
        let msg = ShaftState {
            header: header(t),
            speed_rpm: 2000.0 + 100.0 * k as f64,
            torque_nm: 30.0,
        };
        w.write(shaft, t, t, &to_cdr_payload(&msg).unwrap())
            .unwrap();
    }
    for j in 0..5u64 {
        let t = T0 + (j + 1) * 200_000_000;
        let speed_rpm = 2000.0 + 400.0 * j as f64;
        let levels = HarmonicSpl {
            header: header(t),
            speed_rpm,
            torque_nm: 30.0,
            harmonics: (1..=3)
                .map(|n| HarmonicLevel {
                    order: n,
                    spl_px_db: 100.0 + j as f64 + f64::from(n),
                    spl_py_db: 90.0 + f64::from(n),
                    ..HarmonicLevel::default()
                })
                .collect(),
            ..HarmonicSpl::default()
        };
        w.write(spl, t, t, &to_cdr_payload(&levels).unwrap())
            .unwrap();
        let comparison = HarmonicComparison {
            header: header(t),
            speed_rpm,
            torque_nm: 30.0,
            order: vec![1, 2, 3],
            measured_db: vec![151.0, 152.0, 153.0],
            predicted_db: vec![150.0, 150.5, 154.0],
            difference_db: vec![1.0, 1.5, -1.0],
            ..HarmonicComparison::default()
        };
        w.write(cmp, t, t, &to_cdr_payload(&comparison).unwrap())
            .unwrap();
        let status = DiagnosticStatus {
            level: DiagnosticStatus::WARN,
            name: "gearnoise: <b>bold</b>".into(),
            message: format!("<script>alert({j})</script>{}", "A".repeat(5000)),
            hardware_id: String::new(),
            values: (0..100)
                .map(|i| KeyValue::new(format!("key{i}"), "<i>v</i>"))
                .collect(),
        };
        let array = DiagnosticArray {
            header: header(t),
            status: vec![status],
        };
        w.write(diag, t, t, &to_cdr_payload(&array).unwrap())
            .unwrap();
    }
    w.finish().unwrap();
    bag
}

#[test]
fn a_node_bag_shows_its_recorded_levels_comparison_and_bounded_diagnostics() {
    let dir = tempfile::tempdir().unwrap();
    let bag = node_bag(dir.path());
    let (html, page) = report(dir.path(), "node", &bag, &[]);
    assert_self_contained(&html);
    assert!(html.contains("levels recorded on <code>/gearnoise/harmonics</code>"));
    // Harmonic 1 peaks at 105 dB in the last report, at 3600 rpm.
    let levels = section(&html, "levels");
    assert!(levels.contains("<td>105.00</td><td>3600</td>"), "{levels}");
    // The recorded comparison: energy means of constant levels are those levels.
    let comparison = section(&html, "comparison");
    assert!(comparison.contains("/gearnoise/harmonic_comparison</code>: 5 windows"));
    for row in [
        "<td>151.00</td><td>150.00</td><td>1.00</td>",
        "<td>152.00</td><td>150.50</td><td>1.50</td>",
        "<td>153.00</td><td>154.00</td><td>-1.00</td>",
    ] {
        assert!(comparison.contains(row), "no {row}: {comparison}");
    }
    // Diagnostics: escaped, the message cut to a bounded quote, 12 of 100 values.
    let diagnostics = section(&html, "diagnostics");
    assert!(
        diagnostics.contains("gearnoise: &lt;b&gt;bold&lt;/b&gt;"),
        "{diagnostics}"
    );
    assert!(diagnostics.contains("&lt;script&gt;alert(4)&lt;/script&gt;"));
    assert!(diagnostics.contains("0/5/0/0"), "{diagnostics}");
    assert!(
        !diagnostics.contains(&"A".repeat(300)),
        "the message is not bounded"
    );
    assert!(diagnostics.contains("…(5025 bytes)"), "{diagnostics}");
    assert!(diagnostics.contains("key11 = &lt;i&gt;v&lt;/i&gt;"));
    assert!(
        !diagnostics.contains("key12 ="),
        "more than 12 values listed"
    );
    assert!(!html.contains("<b>bold") && !html.contains("<i>v"));
    assert_loaded_cleanly(&page, &load(&page));
}

//! The page: one HTML document with inline CSS and inline SVG, a Content
//! Security Policy that allows nothing else (no script, no fetch, no font), and
//! every text from the bag escaped and bounded ([`crate::snippet`]).

use std::fmt::Write as _;

use super::charts::{torque_steps, Chart};
use super::sections::{comparison, diagnostics, parameters};
use super::{LevelSource, RunReport, MAX_TOPICS};
use crate::snippet::{snippet, MAX_NAME_BYTES, MAX_QUOTE_BYTES};

/// The page's Content Security Policy: inline styles and `data:` images only.
pub const CSP: &str = "default-src 'none'; img-src data:; style-src 'unsafe-inline'";

const STYLE: &str = "body{font:13px/1.35 sans-serif;margin:10px;color:#222;background:#fff}\
h1{font-size:19px;margin:0 0 4px}h2{font-size:15px;margin:0 0 6px}\
main{display:grid;grid-template-columns:repeat(auto-fit,minmax(460px,1fr));gap:10px}\
section{border:1px solid #ccc;border-radius:4px;padding:8px;min-width:0}\
svg{width:100%;height:auto;display:block}\
table{border-collapse:collapse;margin:4px 0}td,th{border:1px solid #ddd;padding:1px 5px;\
text-align:right}th{background:#f3f3f3}td.t,th.t{text-align:left}\
.note{color:#555}.warn{color:#a40}code{font-size:12px;overflow-wrap:anywhere}\
details{margin-top:4px}summary{cursor:default}";

/// `text` escaped for HTML text and attribute values.
pub fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Outside text (from the bag): bounded to `max` bytes, control characters
/// escaped, then HTML-escaped.
pub fn quote(text: &str, max: usize) -> String {
    esc(&snippet(text, max))
}

/// A number with `d` decimals; `-inf`/`inf`/`n/a` for the non-finite.
pub(super) fn num(v: f64, d: usize) -> String {
    if v.is_nan() {
        "n/a".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:.d$}")
    }
}

/// A table: header cells (first column left-aligned) and rows of cell HTML.
pub(super) fn table(out: &mut String, header: &[&str], rows: &[Vec<String>]) {
    out.push_str("<table><tr>");
    for (i, h) in header.iter().enumerate() {
        let class = if i == 0 { " class=\"t\"" } else { "" };
        let _ = write!(out, "<th{class}>{h}</th>");
    }
    out.push_str("</tr>");
    for row in rows {
        out.push_str("<tr>");
        for (i, cell) in row.iter().enumerate() {
            let class = if i == 0 { " class=\"t\"" } else { "" };
            let _ = write!(out, "<td{class}>{cell}</td>");
        }
        out.push_str("</tr>");
    }
    out.push_str("</table>");
}

pub(super) fn charts_of(out: &mut String, charts: &[Chart], section: &str) {
    for c in charts.iter().filter(|c| c.section == section) {
        out.push_str(&c.svg);
    }
}

/// The whole page.
pub fn page(report: &RunReport, charts: &[Chart]) -> String {
    let bag = quote(&report.input.display().to_string(), MAX_QUOTE_BYTES);
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">\
         <meta name=\"viewport\" content=\"width=device-width\">\
         <title>gearnoise report: {bag}</title><style>{STYLE}</style></head><body>\n"
    );
    header(&mut out, report, &bag);
    out.push_str("<main>\n");
    history(&mut out, report, charts);
    levels(&mut out, report, charts);
    campbell(&mut out, report, charts);
    comparison(&mut out, report, charts);
    parameters(&mut out, report);
    diagnostics(&mut out, report);
    out.push_str("</main></body></html>\n");
    out
}

fn header(out: &mut String, r: &RunReport, bag: &str) {
    let run = &r.run;
    let messages: u64 = run.topics.iter().map(|t| t.messages).sum();
    let speeds = run
        .speed_range(&r.levels)
        .map_or("no speed".into(), |(lo, hi)| {
            format!("{} to {} rpm", num(lo, 0), num(hi, 0))
        });
    let source = match &r.level_source {
        LevelSource::Recorded(topic) => {
            format!("recorded on <code>{}</code>", quote(topic, MAX_NAME_BYTES))
        }
        LevelSource::Replayed { .. } => {
            "replayed: the model run on the bag's inputs (no harmonic reports recorded)".into()
        }
    };
    let _ = writeln!(
        out,
        "<h1 id=\"summary\">gearnoise report: <code>{bag}</code></h1>\
         <p>{:.3} s of log time, {messages} messages on {} topics; pinion speed {speeds}; \
         levels {source}; parameters {}. gearnoise {}.</p>",
        run.duration_s,
        run.topics.len(),
        esc(&r.param_source),
        env!("CARGO_PKG_VERSION"),
    );
}

fn history(out: &mut String, r: &RunReport, charts: &[Chart]) {
    let run = &r.run;
    out.push_str("<section id=\"history\"><h2>Speed and torque history</h2>");
    match &run.drive_topic {
        Some(topic) => {
            let _ = write!(
                out,
                "<p class=\"note\">{} samples of <code>{}</code>.</p>",
                run.drive.len(),
                quote(topic, MAX_NAME_BYTES)
            );
        }
        None => out.push_str(
            "<p class=\"note\">No ShaftState samples (the drive came as JointState): the \
             history is that of the harmonic reports' window means.</p>",
        ),
    }
    charts_of(out, charts, "history");
    let mut rows: Vec<Vec<String>> = Vec::new();
    if let Some(first) = run.drive.first() {
        rows.push(vec![
            num(first.time_s, 3),
            num(first.speed_rpm, 0),
            num(first.torque_nm, 2),
            "start".into(),
        ]);
    }
    let steps = torque_steps(&run.drive);
    for d in steps.iter().take(20) {
        rows.push(vec![
            num(d.time_s, 3),
            num(d.speed_rpm, 0),
            num(d.torque_nm, 2),
            "torque step".into(),
        ]);
    }
    for p in run.profiles.iter().take(20) {
        rows.push(vec![
            num(p.time_s, 3),
            String::new(),
            String::new(),
            format!(
                "{} surface: {} {} µm",
                p.gear,
                esc(&p.kind),
                num(p.amplitude_um, 3)
            ),
        ]);
    }
    if run.drive.is_empty() {
        for l in r.levels.iter().take(MAX_TOPICS) {
            rows.push(vec![
                num(
                    (l.header.stamp.as_nanos() as f64 - run.start_ns as f64) * 1e-9,
                    3,
                ),
                num(l.speed_rpm, 0),
                num(l.torque_nm, 2),
                "harmonic report".into(),
            ]);
        }
    }
    if let Some(last) = run.drive.last() {
        rows.push(vec![
            num(last.time_s, 3),
            num(last.speed_rpm, 0),
            num(last.torque_nm, 2),
            "end".into(),
        ]);
    }
    rows.sort_by(|a, b| {
        let t = |r: &Vec<String>| r[0].parse::<f64>().unwrap_or(f64::INFINITY);
        t(a).total_cmp(&t(b))
    });
    table(
        out,
        &["time [s]", "speed [rpm]", "torque [N·m]", "event"],
        &rows,
    );
    if steps.len() > 20 {
        let _ = write!(
            out,
            "<p class=\"note\">{} torque steps in all; the first 20 are listed.</p>",
            steps.len()
        );
    }
    out.push_str("</section>\n");
}

fn levels(out: &mut String, r: &RunReport, charts: &[Chart]) {
    out.push_str("<section id=\"levels\"><h2>SPL per mesh harmonic against speed</h2>");
    let _ = write!(
        out,
        "<p class=\"note\">{} harmonic reports; levels in dB re 20 µPa at the casing \
         (docs/model.md §9).</p>",
        r.levels.len()
    );
    charts_of(out, charts, "levels");
    let n = r.levels.first().map_or(0, |l| l.harmonics.len());
    let mut rows = Vec::new();
    for i in 0..n {
        let peak = |x: bool| {
            r.levels
                .iter()
                .filter_map(|l| {
                    let h = l.harmonics.get(i)?;
                    let db = if x { h.spl_px_db } else { h.spl_py_db };
                    db.is_finite().then_some((db, l.speed_rpm))
                })
                .max_by(|a, b| a.0.total_cmp(&b.0))
        };
        let cells = |p: Option<(f64, f64)>| match p {
            Some((db, rpm)) => [num(db, 2), num(rpm, 0)],
            None => ["-inf".into(), String::new()],
        };
        let [px, px_rpm] = cells(peak(true));
        let [py, py_rpm] = cells(peak(false));
        rows.push(vec![(i + 1).to_string(), px, px_rpm, py, py_rpm]);
    }
    if rows.is_empty() {
        out.push_str(
            "<p>No harmonic report: the run is shorter than one order-tracking window.</p>",
        );
    } else {
        table(
            out,
            &[
                "n",
                "max L_px [dB]",
                "at [rpm]",
                "max L_py [dB]",
                "at [rpm]",
            ],
            &rows,
        );
    }
    out.push_str("</section>\n");
}

fn campbell(out: &mut String, r: &RunReport, charts: &[Chart]) {
    out.push_str("<section id=\"campbell\"><h2>Campbell crossings passed</h2>");
    let f: Vec<String> = r.naturals_hz.iter().map(|f| num(*f, 1)).collect();
    let _ = write!(
        out,
        "<p class=\"note\">{} natural frequencies [Hz] (as <code>gearnoise modes</code>): {}; \
         mesh harmonic n meets f_r at 60·f_r/(n·z) rpm (docs/model.md §1, §7).</p>",
        r.naturals_model,
        f.join(", ")
    );
    charts_of(out, charts, "campbell");
    if r.crossings.is_empty() {
        out.push_str("<p>No crossing within the run's speed range.</p>");
    } else {
        let rows: Vec<Vec<String>> = r
            .crossings
            .iter()
            .map(|c| {
                vec![
                    c.mode.to_string(),
                    num(c.natural_hz, 1),
                    c.harmonic.to_string(),
                    num(c.rpm, 0),
                    c.first_passed_s.map_or(String::new(), |t| num(t, 3)),
                ]
            })
            .collect();
        table(
            out,
            &[
                "mode",
                "f_r [Hz]",
                "harmonic n",
                "crossing [rpm]",
                "first passed [s]",
            ],
            &rows,
        );
    }
    out.push_str("</section>\n");
}

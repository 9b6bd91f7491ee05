//! The page's comparison, parameter and diagnostics sections (see [`super::html`]).

use std::fmt::Write as _;

use super::charts::Chart;
use super::html::{charts_of, esc, num, quote, table};
use super::{Comparison, LevelSource, RunReport, MAX_STATUS_VALUES, MAX_TOPICS};
use crate::config::{registry, ParamSet};
use crate::snippet::{MAX_NAME_BYTES, MAX_QUOTE_BYTES};

pub(super) fn comparison(out: &mut String, r: &RunReport, charts: &[Chart]) {
    out.push_str("<section id=\"comparison\"><h2>Measured against predicted</h2>");
    match &r.comparison {
        Comparison::Engine { arguments, report } => {
            let args: Vec<String> = arguments
                .iter()
                .map(|a| quote(a, MAX_QUOTE_BYTES))
                .collect();
            let _ = write!(
                out,
                "<p class=\"note\">As <code>gearnoise compare BAG {}</code>: measured \
                 <code>{}</code>, predicted <code>{}</code>; rms levels in dB re 1 µm/s²; \
                 delay removed {} ms over {} windows.</p>",
                args.join(" "),
                quote(&report.measured, MAX_QUOTE_BYTES),
                quote(&report.predicted, MAX_QUOTE_BYTES),
                num(report.alignment.delay_s * 1e3, 3),
                report.windows
            );
            let o = &report.overall;
            let _ = write!(
                out,
                "<p>RMS dB error <b>{} dB</b>, mean {} dB (positive: measured louder), order-track \
                 correlation {}.</p>",
                num(o.rms_db_error, 2),
                num(o.mean_db_error, 2),
                num(o.track_correlation, 3)
            );
            let rows: Vec<Vec<String>> = report
                .harmonics
                .iter()
                .map(|h| {
                    vec![
                        h.levels.order.to_string(),
                        num(h.levels.measured_db, 2),
                        num(h.levels.predicted_db, 2),
                        num(h.levels.difference_db, 2),
                        num(h.track_correlation, 3),
                    ]
                })
                .collect();
            table(
                out,
                &[
                    "n",
                    "measured [dB]",
                    "predicted [dB]",
                    "difference [dB]",
                    "track corr.",
                ],
                &rows,
            );
        }
        Comparison::Recorded { topic, windows } => recorded_comparison(out, topic, windows),
        Comparison::None { candidates } => {
            out.push_str(
                "<p><b>No comparison</b>: none was asked for (<code>gearnoise report BAG -- \
                 --measured TOPIC:FIELD …</code>) and the bag records no live comparison \
                 (HarmonicComparison).</p>",
            );
            if candidates.is_empty() {
                out.push_str("<p>The bag has no measured stream: every topic is one gearnoise reads or writes.</p>");
            } else {
                out.push_str("<p>Topics that may hold a measured stream:</p>");
                let rows: Vec<Vec<String>> = candidates
                    .iter()
                    .take(MAX_TOPICS)
                    .map(|(t, ty, n)| {
                        vec![
                            format!("<code>{}</code>", quote(t, MAX_NAME_BYTES)),
                            quote(ty, MAX_NAME_BYTES),
                            n.to_string(),
                        ]
                    })
                    .collect();
                table(out, &["topic", "type", "messages"], &rows);
            }
        }
    }
    charts_of(out, charts, "comparison");
    out.push_str("</section>\n");
}

fn recorded_comparison(
    out: &mut String,
    topic: &str,
    windows: &[crate::messages::HarmonicComparison],
) {
    let _ = write!(
        out,
        "<p class=\"note\">Recorded live by the node on <code>{}</code>: {} windows; rms levels \
         in dB re 1 µm/s², energy means over the windows.</p>",
        quote(topic, MAX_NAME_BYTES),
        windows.len()
    );
    let n = windows
        .iter()
        .map(|w| w.order.len())
        .max()
        .unwrap_or(0)
        .min(200);
    let mean_db = |pick: &dyn Fn(&crate::messages::HarmonicComparison) -> Option<f64>| {
        crate::compare::report::level_db(
            windows
                .iter()
                .filter_map(pick)
                .map(|db| 10f64.powf(db / 20.0) * std::f64::consts::SQRT_2 * 1e-6),
        )
    };
    let rows: Vec<Vec<String>> = (0..n)
        .map(|i| {
            let m = mean_db(&|w| w.measured_db.get(i).copied());
            let p = mean_db(&|w| w.predicted_db.get(i).copied());
            vec![(i + 1).to_string(), num(m, 2), num(p, 2), num(m - p, 2)]
        })
        .collect();
    table(
        out,
        &["n", "measured [dB]", "predicted [dB]", "difference [dB]"],
        &rows,
    );
}

pub(super) fn parameters(out: &mut String, r: &RunReport) {
    out.push_str("<section id=\"parameters\"><h2>Parameters</h2>");
    let preset = ParamSet::nasa_glenn();
    let row = |name: &str, params: &ParamSet| {
        let unit = registry::find(name).map_or("", |s| s.unit);
        vec![
            format!("<code>{}</code>", esc(name)),
            format!(
                "<code>{}</code>",
                quote(&params.get(name).to_yaml_flow(), MAX_QUOTE_BYTES)
            ),
            format!(
                "<code>{}</code>",
                quote(&preset.get(name).to_yaml_flow(), MAX_QUOTE_BYTES)
            ),
            esc(unit),
        ]
    };
    let changed: Vec<Vec<String>> = r
        .params
        .iter()
        .filter(|(name, v)| v.to_yaml_flow() != preset.get(name).to_yaml_flow())
        .map(|(name, _)| row(name, &r.params))
        .collect();
    let _ = write!(
        out,
        "<p class=\"note\">From {}; {} of {} differ from the nasa-glenn preset.</p>",
        esc(&r.param_source),
        changed.len(),
        r.params.iter().count()
    );
    let header = ["name", "value", "preset", "unit"];
    if !changed.is_empty() {
        table(out, &header, &changed);
    }
    let all: Vec<Vec<String>> = r
        .params
        .iter()
        .map(|(name, _)| row(name, &r.params))
        .collect();
    out.push_str("<details><summary>Every parameter</summary>");
    table(out, &header, &all);
    out.push_str("</details></section>\n");
}

pub(super) fn diagnostics(out: &mut String, r: &RunReport) {
    out.push_str("<section id=\"diagnostics\"><h2>Diagnostics</h2>");
    for w in &r.warnings {
        let _ = write!(
            out,
            "<p class=\"warn\">warning: {}</p>",
            quote(w, MAX_QUOTE_BYTES)
        );
    }
    if let LevelSource::Replayed { rejected, blocks } = &r.level_source {
        let list: Vec<String> = rejected
            .iter()
            .map(|(k, n)| format!("{} × {n}", quote(k, MAX_NAME_BYTES)))
            .collect();
        let _ =
            write!(
            out,
            "<p>Replay: {blocks} vibration blocks, {} harmonic reports; rejected inputs: {}.</p>",
            r.levels.len(),
            if list.is_empty() { "none".into() } else { list.join(", ") }
        );
    }
    let run = &r.run;
    if run.statuses.is_empty() {
        out.push_str("<p>No recorded diagnostics (DiagnosticArray messages).</p>");
    } else {
        let _ = write!(
            out,
            "<p class=\"note\">{} DiagnosticArray messages; the latest status of each name:</p>",
            run.diagnostic_messages
        );
        let level = |l: u8| ["OK", "WARN", "ERROR", "STALE"][usize::from(l.min(3))];
        let rows: Vec<Vec<String>> = run
            .statuses
            .iter()
            .map(|s| {
                let values: Vec<String> = s
                    .last
                    .values
                    .iter()
                    .take(MAX_STATUS_VALUES)
                    .map(|kv| {
                        format!(
                            "{} = {}",
                            quote(&kv.key, MAX_NAME_BYTES),
                            quote(&kv.value, MAX_NAME_BYTES)
                        )
                    })
                    .collect();
                vec![
                    quote(&s.last.name, MAX_NAME_BYTES),
                    level(s.last.level).into(),
                    quote(&s.last.message, MAX_QUOTE_BYTES),
                    format!(
                        "{}/{}/{}/{}",
                        s.levels[0], s.levels[1], s.levels[2], s.levels[3]
                    ),
                    num(s.time_s, 3),
                    values.join("; "),
                ]
            })
            .collect();
        table(
            out,
            &[
                "name",
                "level",
                "message",
                "OK/WARN/ERROR/STALE",
                "at [s]",
                "values",
            ],
            &rows,
        );
        if run.statuses_left_out > 0 {
            let _ = write!(
                out,
                "<p class=\"note\">{} statuses of further names are not listed.</p>",
                run.statuses_left_out
            );
        }
    }
    let rows: Vec<Vec<String>> = run
        .topics
        .iter()
        .take(MAX_TOPICS)
        .map(|t| {
            vec![
                format!("<code>{}</code>", quote(&t.topic, MAX_NAME_BYTES)),
                quote(&t.type_name, MAX_NAME_BYTES),
                t.messages.to_string(),
            ]
        })
        .collect();
    out.push_str("<details><summary>Topics</summary>");
    table(out, &["topic", "type", "messages"], &rows);
    if run.topics.len() > MAX_TOPICS {
        let _ = write!(
            out,
            "<p class=\"note\">{} topics in all.</p>",
            run.topics.len()
        );
    }
    out.push_str("</details></section>\n");
}

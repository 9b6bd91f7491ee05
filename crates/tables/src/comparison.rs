//! The table of `compare`: one row per (scope, harmonic), the scope being the
//! whole run, one speed × torque segment or one order-tracking window
//! (docs/parquet.md). Levels in dB re 1 µm/s², rms, as in the JSON.

use arrow_array::RecordBatch;
use gearnoise_core::config::ParamSet;
use gearnoise_core::error::Result;
use gearnoise_session::compare::CompareReport;

use crate::columns::Table;
use crate::harmonics::finish;
use crate::provenance::{push_provenance, ParamsColumns, Provenance};

/// What one row describes, beyond its harmonic.
#[derive(Default)]
struct Scope {
    kind: &'static str,
    segment: Option<u32>,
    window: Option<u32>,
    time_s: Option<f64>,
    speed_rpm: Option<f64>,
    torque_nm: Option<f64>,
    speed_range_rpm: Option<[f64; 2]>,
    torque_range_nm: Option<[f64; 2]>,
    windows: Option<u32>,
}

/// Measured and predicted level of one harmonic, and what only run rows have.
#[derive(Default)]
struct Row {
    n: usize,
    measured_db: f64,
    predicted_db: f64,
    track_correlation: Option<f64>,
    measured_peak_rpm: Option<f64>,
    predicted_peak_rpm: Option<f64>,
}

/// The comparison `report` of the bag `provenance` names, with the
/// parameters the prediction ran on (`params`).
pub fn comparison_table(
    report: &CompareReport,
    params: &ParamSet,
    provenance: &Provenance,
) -> Result<RecordBatch> {
    let mut t = Table::default();
    let columns = ParamsColumns::of(params);
    let run = Scope {
        kind: "run",
        windows: Some(report.windows as u32),
        ..Scope::default()
    };
    for h in &report.harmonics {
        let row = Row {
            n: h.levels.order,
            measured_db: h.levels.measured_db,
            predicted_db: h.levels.predicted_db,
            track_correlation: Some(h.track_correlation),
            measured_peak_rpm: Some(h.measured_peak_rpm),
            predicted_peak_rpm: Some(h.predicted_peak_rpm),
        };
        push(&mut t, report, &columns, provenance, &run, &row);
    }
    for (k, s) in report.segments.iter().enumerate() {
        let scope = Scope {
            kind: "segment",
            segment: Some(k as u32),
            speed_rpm: Some(s.mean_speed_rpm),
            torque_nm: Some(s.mean_torque_nm),
            speed_range_rpm: Some(s.speed_rpm),
            torque_range_nm: Some(s.torque_nm),
            windows: Some(s.windows as u32),
            ..Scope::default()
        };
        for l in &s.harmonics {
            let row = Row {
                n: l.order,
                measured_db: l.measured_db,
                predicted_db: l.predicted_db,
                ..Row::default()
            };
            push(&mut t, report, &columns, provenance, &scope, &row);
        }
    }
    for (w, p) in report.tracks.iter().enumerate() {
        let scope = Scope {
            kind: "window",
            window: Some(w as u32),
            time_s: Some(p.time_s),
            speed_rpm: Some(p.speed_rpm),
            torque_nm: Some(p.torque_nm),
            ..Scope::default()
        };
        for (i, (&m, &pr)) in p.measured_db.iter().zip(&p.predicted_db).enumerate() {
            let row = Row {
                n: i + 1,
                measured_db: m,
                predicted_db: pr,
                ..Row::default()
            };
            push(&mut t, report, &columns, provenance, &scope, &row);
        }
    }
    finish(t)
}

fn push(
    t: &mut Table,
    report: &CompareReport,
    columns: &ParamsColumns,
    provenance: &Provenance,
    scope: &Scope,
    row: &Row,
) {
    t.text("command", Some(&provenance.command));
    t.text("scope", Some(scope.kind));
    t.u32("segment", "-", scope.segment);
    t.u32("window", "-", scope.window);
    t.f64("time_s", "s", scope.time_s);
    t.f64("speed_rpm", "rpm", scope.speed_rpm);
    t.f64("torque_nm", "N·m", scope.torque_nm);
    t.f64("speed_lo_rpm", "rpm", scope.speed_range_rpm.map(|r| r[0]));
    t.f64("speed_hi_rpm", "rpm", scope.speed_range_rpm.map(|r| r[1]));
    t.f64("torque_lo_nm", "N·m", scope.torque_range_nm.map(|r| r[0]));
    t.f64("torque_hi_nm", "N·m", scope.torque_range_nm.map(|r| r[1]));
    t.u32("windows", "-", scope.windows);
    t.u32("n", "-", Some(row.n as u32));
    let db = "dB re 1 µm/s²";
    t.f64("measured_db", db, Some(row.measured_db));
    t.f64("predicted_db", db, Some(row.predicted_db));
    t.f64(
        "difference_db",
        "dB",
        Some(row.measured_db - row.predicted_db),
    );
    t.f64("track_correlation", "-", row.track_correlation);
    t.f64("measured_peak_rpm", "rpm", row.measured_peak_rpm);
    t.f64("predicted_peak_rpm", "rpm", row.predicted_peak_rpm);
    t.text("measured", Some(&report.measured));
    t.text("predicted", Some(&report.predicted));
    t.f64("delay_s", "s", Some(report.alignment.delay_s));
    t.f64(
        "delay_samples",
        "samples",
        Some(report.alignment.delay_samples),
    );
    push_provenance(t, provenance, columns);
}

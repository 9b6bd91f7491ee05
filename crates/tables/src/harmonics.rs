//! The harmonic tables of `analyze` and `sweep`: one row per operating point
//! and mesh harmonic (and per shaft order, when the excitation is not
//! mesh-periodic), the columns of docs/parquet.md.

use arrow_array::RecordBatch;
use gearnoise_core::config::{registry, ParamSet};
use gearnoise_core::error::{Error, Result};
use gearnoise_model::analysis::{AnalysisReport, Grid, HarmonicRow, SweepPoint};

use crate::columns::Table;
use crate::provenance::{push_provenance, ParamsColumns, Provenance};

/// One operating point: its index, swept values and parameter set.
struct Point<'a> {
    index: u32,
    swept: Vec<(&'static str, f64, bool)>,
    params: &'a ParamSet,
    columns: ParamsColumns,
}

/// The table of one `analyze` run: point 0, a row per harmonic, then a row
/// per order (the hunting-period spectrum; `n` is null there).
pub fn analysis_table(
    report: &AnalysisReport,
    params: &ParamSet,
    provenance: &Provenance,
) -> Result<RecordBatch> {
    let mut t = Table::default();
    let point = Point {
        index: 0,
        swept: Vec::new(),
        params,
        columns: ParamsColumns::of(params),
    };
    for row in report.harmonics.iter().chain(&report.orders) {
        push(&mut t, provenance, &point, Some(row), None);
    }
    finish(t)
}

/// The table of a sweep: the swept parameters as columns after `point`, a
/// row per grid point and harmonic; a failed point is one row with null
/// levels and its `error`.
pub fn sweep_table(
    base: &ParamSet,
    grid: &Grid,
    points: &[SweepPoint],
    provenance: &Provenance,
) -> Result<RecordBatch> {
    let mut t = Table::default();
    for (k, p) in points.iter().enumerate() {
        let params = grid.params(base, k)?;
        let swept = grid
            .axes
            .iter()
            .zip(&p.indices)
            .map(|(a, &i)| (a.name, a.values[i], a.integer))
            .collect();
        let point = Point {
            index: k as u32,
            swept,
            params: &params,
            columns: ParamsColumns::of(&params),
        };
        match &p.outcome {
            Ok(r) => {
                for row in &r.harmonics {
                    push(&mut t, provenance, &point, Some(row), None);
                }
            }
            Err(e) => push(&mut t, provenance, &point, None, Some(&e.to_string())),
        }
    }
    finish(t)
}

pub(crate) fn finish(t: Table) -> Result<RecordBatch> {
    t.finish()
        .map_err(|e| Error::Unsupported(format!("results table: {e}")))
}

/// The registry's unit of a parameter (`-` when it has none).
fn unit_of(name: &str) -> &'static str {
    registry::find(name).map_or("-", |s| s.unit)
}

fn push(
    t: &mut Table,
    provenance: &Provenance,
    point: &Point,
    row: Option<&HarmonicRow>,
    error: Option<&str>,
) {
    t.text("command", Some(&provenance.command));
    t.u32("point", "-", Some(point.index));
    for &(name, value, integer) in &point.swept {
        if integer {
            t.i64(name, unit_of(name), Some(value as i64));
        } else {
            t.f64(name, unit_of(name), Some(value));
        }
    }
    let p = point.params;
    t.f64("speed_rpm", "rpm", Some(p.f64("operating.speed_rpm")));
    t.f64("torque_nm", "N·m", Some(p.f64("operating.torque_nm")));
    t.u32("n", "-", row.and_then(|r| r.n).map(|n| n as u32));
    t.f64("order", "-", row.and_then(|r| r.order));
    let value = |f: fn(&HarmonicRow) -> f64| row.map(f);
    t.f64("frequency_hz", "Hz", value(|r| r.frequency_hz));
    t.f64("dh_um", "µm", value(|r| r.dh_um));
    t.f64("ste_um", "µm", value(|r| r.ste_um));
    t.f64("dte_um", "µm", value(|r| r.dte_um));
    t.f64("a_px_mps2", "m/s²", value(|r| r.accel_mps2.px));
    t.f64("a_py_mps2", "m/s²", value(|r| r.accel_mps2.py));
    t.f64("a_gx_mps2", "m/s²", value(|r| r.accel_mps2.gx));
    t.f64("a_gy_mps2", "m/s²", value(|r| r.accel_mps2.gy));
    t.f64("f_px_n", "N", value(|r| r.bearing_force_n.px));
    t.f64("f_py_n", "N", value(|r| r.bearing_force_n.py));
    t.f64("f_gx_n", "N", value(|r| r.bearing_force_n.gx));
    t.f64("f_gy_n", "N", value(|r| r.bearing_force_n.gy));
    let spl = row.and_then(|r| r.spl_db);
    t.f64("l_px_db", "dB re 20 µPa", spl.map(|l| l.x));
    t.f64("l_py_db", "dB re 20 µPa", spl.map(|l| l.y));
    t.f64("l_min_db", "dB re 20 µPa", spl.map(|l| l.min));
    t.f64("l_max_db", "dB re 20 µPa", spl.map(|l| l.max));
    t.text("error", error);
    push_provenance(t, provenance, &point.columns);
}

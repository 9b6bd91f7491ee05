//! The table of `replay`: the harmonic reports the replay published, one row
//! per (report, harmonic), the same numbers as the `HarmonicSpl` messages of
//! the output bag (docs/parquet.md).

use arrow_array::RecordBatch;
use gearnoise_core::config::ParamSet;
use gearnoise_core::error::Result;
use gearnoise_messages::{HarmonicLevel, HarmonicSpl};

use crate::columns::Table;
use crate::harmonics::finish;
use crate::provenance::{push_provenance, ParamsColumns, Provenance};

/// The `reports` of a replay (in publishing order) of the bag `provenance`
/// names, run on `params`.
pub fn replay_table(
    reports: &[HarmonicSpl],
    params: &ParamSet,
    provenance: &Provenance,
) -> Result<RecordBatch> {
    let mut t = Table::default();
    let columns = ParamsColumns::of(params);
    for (k, r) in reports.iter().enumerate() {
        for h in &r.harmonics {
            t.text("command", Some(&provenance.command));
            t.u32("report", "-", Some(k as u32));
            t.time_ns("time", Some(r.header.stamp.as_nanos()));
            push_levels(&mut t, r, h);
            push_provenance(&mut t, provenance, &columns);
        }
    }
    finish(t)
}

/// The columns of one (report, harmonic) after its index and time: the
/// report's operating point and window, the harmonic and its levels (also
/// the rows of `read_bag` on a HarmonicSpl topic).
pub(crate) fn push_levels(t: &mut Table, r: &HarmonicSpl, h: &HarmonicLevel) {
    t.f64("speed_rpm", "rpm", Some(r.speed_rpm));
    t.f64("torque_nm", "N·m", Some(r.torque_nm));
    t.f64("mesh_frequency_hz", "Hz", Some(r.mesh_frequency_hz));
    t.u32("revolutions", "-", Some(r.revolutions));
    t.u32("n", "-", Some(h.order));
    t.f64("frequency_hz", "Hz", Some(h.frequency_hz));
    t.f64("a_px_mps2", "m/s²", Some(h.accel_px));
    t.f64("a_py_mps2", "m/s²", Some(h.accel_py));
    t.f64("a_gx_mps2", "m/s²", Some(h.accel_gx));
    t.f64("a_gy_mps2", "m/s²", Some(h.accel_gy));
    t.f64("f_px_n", "N", Some(h.bearing_force_px));
    t.f64("f_py_n", "N", Some(h.bearing_force_py));
    t.f64("f_gx_n", "N", Some(h.bearing_force_gx));
    t.f64("f_gy_n", "N", Some(h.bearing_force_gy));
    t.f64("l_px_db", "dB re 20 µPa", Some(h.spl_px_db));
    t.f64("l_py_db", "dB re 20 µPa", Some(h.spl_py_db));
    t.f64("l_min_db", "dB re 20 µPa", Some(h.spl_min_db));
    t.f64("l_max_db", "dB re 20 µPa", Some(h.spl_max_db));
}

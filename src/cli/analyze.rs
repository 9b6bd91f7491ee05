//! `gearnoise analyze`: the harmonic table of one operating point.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::ConfigArgs;
use crate::analysis::{
    level_differences, AnalysisReport, HarmonicRow, NO_EXCITATION_FLOOR_MPS2,
    NO_EXCITATION_RELATIVE_FLOOR_DB,
};
use crate::dynamics::Method;
use crate::tables::{analysis_table, write_parquet, Provenance};
use gearnoise_commands::analyze as commands;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Monodromy-matrix shooting (default).
    Shooting,
    /// Transient integration until the state repeats.
    Transient,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum Reference {
    /// The same configuration with smooth surfaces on both gears.
    Smooth,
    /// The LTI counterpart of the chosen model.
    Lti,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Steady-state method.
    #[arg(long, value_enum, default_value = "shooting")]
    method: MethodArg,
    /// Also print level differences ΔL against a reference configuration.
    #[arg(long, value_enum)]
    relative_to: Option<Reference>,
    /// Also write the harmonic table to FILE as Apache Parquet (docs/parquet.md).
    #[arg(long, value_name = "FILE")]
    parquet: Option<PathBuf>,
}

pub fn run(args: &AnalyzeArgs) -> anyhow::Result<()> {
    let params = args.config.load()?;
    let method = match args.method {
        MethodArg::Shooting => Method::Shooting,
        MethodArg::Transient => Method::Transient,
    };
    let relative_to = args.relative_to.map(|r| match r {
        Reference::Smooth => commands::Reference::Smooth,
        Reference::Lti => commands::Reference::Lti,
    });
    let analysis = commands::run(&params, method, relative_to)?;
    let report = &analysis.report;
    if let Some(path) = &args.parquet {
        let table = analysis_table(report, &params, &Provenance::of_command("analyze"))?;
        write_parquet("--parquet", path, &table)?;
        // stdout stays the table or the JSON document.
        eprintln!("wrote {}", path.display());
    }
    if args.json {
        let value = analysis.to_json();
        println!("{}", serde_json::to_string_pretty(&value).expect("json"));
    } else {
        print!(
            "{}",
            table(report, analysis.reference.as_ref().map(|(_, r)| r))
        );
    }
    Ok(())
}

/// The SPL columns' names (docs/model.md §9): L_px, L_py and the thesis's range of the total
/// level, 10 log10(|p_x² ∓ p_y²|/p_ref²) (mean squares: an energy range, not the coherent one).
const SPL_HEADER: [&str; 3] = ["L_px [dB]", "L_py [dB]", "L_x±y [dB]"];

fn spl_cells(h: &HarmonicRow) -> String {
    match &h.spl_db {
        Some(l) => format!(
            "{:>10.2} {:>10.2} {:>15}",
            l.x,
            l.y,
            super::level_range(l.min, l.max)
        ),
        None => format!("{:>10} {:>10} {:>15}", "-", "-", "-"),
    }
}

fn table(r: &AnalysisReport, reference: Option<&AnalysisReport>) -> String {
    let floquet = r.floquet_multiplier.map_or_else(
        || "none (contact loss: nonlinear)".to_string(),
        |f| format!("{f:.4}"),
    );
    let contraction = r.transient_contraction.map_or_else(String::new, |c| {
        format!("  transient per-period contraction {c:.4}")
    });
    let mut s = format!(
        "model {}  mesh frequency {:.1} Hz  period {} mesh cycle(s)  max |Floquet multiplier| {floquet}{contraction}\n",
        r.model, r.mesh_frequency_hz, r.period_cycles
    );
    let [lx, ly, range] = SPL_HEADER;
    s.push_str(&format!(
        "{:>3} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {lx:>10} {ly:>10} {range:>15}\n",
        "n",
        "f [Hz]",
        "dh [µm]",
        "ste [µm]",
        "dte [µm]",
        "a_px",
        "a_py",
        "a_gx",
        "a_gy",
        "F_px [N]",
        "F_py [N]",
    ));
    let line = |h: &HarmonicRow, label: String| {
        format!(
            "{label:>3} {:>9.1} {:>9.4} {:>9.4} {:>9.4} {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>9.3} {:>9.3} {}\n",
            h.frequency_hz,
            h.dh_um,
            h.ste_um,
            h.dte_um,
            h.accel_mps2.px,
            h.accel_mps2.py,
            h.accel_mps2.gx,
            h.accel_mps2.gy,
            h.bearing_force_n.px,
            h.bearing_force_n.py,
            spl_cells(h)
        )
    };
    for h in &r.harmonics {
        s.push_str(&line(h, h.n.unwrap_or(0).to_string()));
    }
    s.push_str(
        "(accelerations a in m/s² and bearing forces F in N: single-sided peak amplitudes; \
         L_px, L_py: rms sound pressure levels at the casing, dB re 20 µPa; L_x±y: the thesis's \
         range of the total level, 10 log10(|p_x² − p_y²|/p_ref²) to 10 log10((p_x² + p_y²)/p_ref²) \
         with rms pressures: the difference to the sum of the two paths' mean squares \
         (docs/model.md §9), not the coherent 20 log10(|p_x ∓ p_y|/p_ref))\n",
    );
    if let Some(reference) = reference {
        s.push_str("\nΔL against the reference [dB]:   ΔL_px    ΔL_py  (a_gx, a_gy)\n");
        let cell = |d: Option<f64>, width: usize| match d {
            Some(v) => format!("{v:>width$.2}"),
            None => format!("{:>width$}", "no excitation"),
        };
        let mut none = false;
        for d in level_differences(r, reference) {
            none |= [d.l_px_db, d.l_py_db, d.a_gx_db, d.a_gy_db].contains(&None);
            s.push_str(&format!(
                "{:>3} {} {}  ({}, {})\n",
                d.n.unwrap_or(0),
                cell(d.l_px_db, 30),
                cell(d.l_py_db, 13),
                cell(d.a_gx_db, 0),
                cell(d.a_gy_db, 0),
            ));
        }
        if none {
            s.push_str(&format!(
                "(no excitation: the reference's acceleration is below {NO_EXCITATION_FLOOR_MPS2:e} m/s² \
                 or {} dB under the channel's strongest harmonic, so a level ratio would only \
                 measure numerical residue)\n",
                -NO_EXCITATION_RELATIVE_FLOOR_DB
            ));
        }
    }
    if !r.orders.is_empty() {
        s.push_str(&format!(
            "\n{} shaft orders in the JSON output (--json)\n",
            r.orders.len()
        ));
    }
    s
}

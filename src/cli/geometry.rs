//! `gearnoise geometry`.

use clap::Args;

use super::ConfigArgs;
use crate::reports::geometry::{geometry_report, GeometryReport};

#[derive(Debug, Args)]
pub struct GeometryArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &GeometryArgs) -> anyhow::Result<()> {
    let params = args.config.load()?;
    let report = geometry_report(&params)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("report serialises")
        );
    } else {
        print!("{}", table(&report));
    }
    Ok(())
}

fn table(r: &GeometryReport) -> String {
    let mut s = String::new();
    // Wide enough for the longest label (the roll-angle rows).
    let mut row = |label: &str, value: String| s.push_str(&format!("{label:<47} {value}\n"));
    let pg = |p: &crate::reports::geometry::PerGear, d: usize| {
        format!("{:.d$} / {:.d$}", p.pinion, p.gear)
    };
    row(
        "teeth (pinion / gear)",
        format!("{} / {}", r.teeth.pinion, r.teeth.gear),
    );
    row("module [mm]", format!("{:.4}", r.module_mm));
    row("pitch diameter [mm]", pg(&r.pitch_diameter_mm, 3));
    row("base diameter [mm]", pg(&r.base_diameter_mm, 3));
    row("outside diameter [mm]", pg(&r.outside_diameter_mm, 3));
    row("root diameter [mm]", pg(&r.root_diameter_mm, 3));
    row(
        "operating pressure angle [deg]",
        format!("{:.4}", r.operating_pressure_angle_deg),
    );
    row(
        "line of action T1T2 [mm]",
        format!("{:.3}", r.line_of_action_mm),
    );
    row("base pitch [mm]", format!("{:.4}", r.base_pitch_mm));
    row("contact ratio", format!("{:.4}", r.contact_ratio));
    row(
        "contact start / pitch / end from T1 [mm]",
        format!(
            "{:.3} / {:.3} / {:.3}",
            r.contact_start_mm, r.pitch_point_mm, r.contact_end_mm
        ),
    );
    row(
        "approach / recess length [mm]",
        format!(
            "{:.3} ({:.0} %) / {:.3}",
            r.approach_length_mm,
            100.0 * r.approach_fraction,
            r.recess_length_mm
        ),
    );
    row(
        "SAP diameter (pinion) [mm]",
        format!("{:.2}", r.sap_diameter_mm),
    );
    row(
        "LPSTC diameter (pinion) [mm]",
        format!("{:.2}", r.lpstc_diameter_mm),
    );
    row(
        "HPSTC diameter (pinion) [mm]",
        format!("{:.2}", r.hpstc_diameter_mm),
    );
    for (name, a) in [
        ("pinion", &r.roll_angles_deg.pinion),
        ("gear", &r.roll_angles_deg.gear),
    ] {
        row(
            &format!("roll angles {name} SAP/LPSTC/P/HPSTC/tip [deg]"),
            format!(
                "{:.2} / {:.2} / {:.2} / {:.2} / {:.2}",
                a.sap, a.lpstc, a.pitch, a.hpstc, a.tip
            ),
        );
    }
    row(
        &format!("mesh frequency at {} rpm [Hz]", r.speed_rpm),
        format!(
            "{:.1} (period {:.4} ms)",
            r.mesh_frequency_hz, r.mesh_period_ms
        ),
    );
    row(
        "hunting period [mesh cycles]",
        r.hunting_period_cycles.to_string(),
    );
    let k = &r.mesh_stiffness;
    row(
        &format!("mesh stiffness ({}) mean [MN/m]", k.model),
        format!(
            "{:.3} (min {:.3}, max {:.3})",
            k.mean_mn_per_m, k.min_mn_per_m, k.max_mn_per_m
        ),
    );
    row(
        "  normalised harmonics 1-5",
        join(&k.normalised_harmonics, 4),
    );
    row(
        "  effective (loaded pairs) [MN/m]",
        format!("{:.3}", k.effective_mn_per_m),
    );
    let e = &r.static_transmission_error;
    row(
        &format!("static TE at {} N·m: mean [µm]", e.torque_nm),
        format!("{:.4}", e.mean_um),
    );
    row("  harmonics 1-5 [µm]", join(&e.harmonics_um, 5));
    s
}

fn join(v: &[f64], d: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.d$}"))
        .collect::<Vec<_>>()
        .join("  ")
}

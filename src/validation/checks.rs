//! What each check of `gearnoise validate` computes, its tolerance and why
//! model and thesis differ. The thesis took k(t) from LDP/CALYX and used the
//! measured Γ of the NASA rig; the defaults here use the simplified stiffness
//! (docs/model.md §3.1) and the constant Γ = 0.4/0.2 Pa/g. Tolerances are what
//! the defaults achieve, with the reason; none hides an unexplained gap.

use super::thesis as t;
use super::{Measure, Sample};
use crate::acoustics::{spl_at, TransferFunction};
use crate::analysis::{analyze, AnalysisReport};
use crate::config::ParamSet;
use crate::dynamics::lti::natural_frequencies;
use crate::dynamics::{GearSystem, Method};
use crate::error::Result;

/// One check: its description and how to compute its samples from a
/// parameter set (the preset with one stiffness × damping combination).
pub struct CheckSpec {
    pub title: &'static str,
    pub source: &'static str,
    pub conditions: &'static str,
    pub why: &'static str,
    pub compute: fn(&ParamSet) -> Result<Vec<Sample>>,
}

/// The measured transfer functions of the NASA rig at the first five mesh
/// harmonics at 4875 rpm (docs/model.md §9), the file shipped as an example.
const MEASURED_GAMMA_CSV: &str = include_str!("../../launch-configs/nasa_rig_transfer.csv");

/// The steady-state table of `base` with `sets` applied (shooting).
pub(super) fn run(base: &ParamSet, sets: &[String]) -> Result<AnalysisReport> {
    let mut p = base.clone();
    for s in sets {
        p.apply_set(s)?;
    }
    analyze(&p, Method::Shooting)
}

fn sample(quantity: String, thesis: f64, model: f64, measure: Measure) -> Sample {
    Sample {
        quantity,
        thesis,
        model,
        measure,
    }
}

/// The five mesh-harmonic samples of `model` against `thesis`.
fn harmonics(
    label: &str,
    unit: &str,
    thesis: &[f64; 5],
    model: impl Fn(usize) -> f64,
    measure: impl Fn(f64) -> Measure,
) -> Vec<Sample> {
    (0..5)
        .map(|i| {
            let q = format!("{label}, ω̄ = {} [{unit}]", i + 1);
            sample(q, thesis[i], model(i), measure(thesis[i]))
        })
        .collect()
}

fn modes_of(base: &ParamSet, sets: &[&str], thesis: &[f64; 5], tol: f64) -> Result<Vec<Sample>> {
    let mut p = base.clone();
    for s in sets {
        p.apply_set(s)?;
    }
    let modes = natural_frequencies(&GearSystem::from_params(&p.typed())?);
    Ok((0..5)
        .map(|i| {
            let q = format!("f_{} [Hz]", i + 2);
            sample(q, thesis[i], modes.six_dof_hz[i + 1], Measure::Percent(tol))
        })
        .collect())
}

fn modes_baseline(base: &ParamSet) -> Result<Vec<Sample>> {
    modes_of(base, &[], &t::MODES_BASELINE_HZ, 0.5)
}

fn modes_stiff(base: &ParamSet) -> Result<Vec<Sample>> {
    let sets = [
        "bearings.pinion.kx_mn_per_m=460",
        "bearings.pinion.ky_mn_per_m=230",
        "bearings.gear.kx_mn_per_m=138",
        "bearings.gear.ky_mn_per_m=138",
    ];
    modes_of(base, &sets, &t::MODES_STIFF_HZ, 1.0)
}

fn mode_1dof(base: &ParamSet) -> Result<Vec<Sample>> {
    let modes = natural_frequencies(&GearSystem::from_params(&base.typed())?);
    Ok(vec![sample(
        "f_2 of the 1DOF [Hz]".into(),
        t::MODE_1DOF_HZ,
        modes.one_dof_hz[0],
        Measure::Percent(0.5),
    )])
}

/// DTE tolerance: 10 dB, or 0.1 µm where the thesis prints 0.0.
fn dte_measure(thesis: f64) -> Measure {
    if thesis > 0.0 {
        Measure::AmplitudeDb(10.0)
    } else {
        Measure::Micrometre(0.1)
    }
}

fn dte(base: &ParamSet, model: &str, thesis: &[f64; 5]) -> Result<Vec<Sample>> {
    let r = run(base, &[format!("analysis.model={model}")])?;
    Ok(harmonics(
        "ξ",
        "µm",
        thesis,
        |i| r.harmonics[i].dte_um,
        dte_measure,
    ))
}

fn dte_6dof(base: &ParamSet) -> Result<Vec<Sample>> {
    dte(base, "6dof-ltv", &t::DTE_6DOF_UM)
}

fn dte_1dof(base: &ParamSet) -> Result<Vec<Sample>> {
    dte(base, "1dof-ltv", &t::DTE_1DOF_UM)
}

pub(super) fn spl_levels(r: &AnalysisReport) -> Vec<(f64, f64)> {
    r.harmonics
        .iter()
        .map(|h| h.spl_db.map_or((f64::NAN, f64::NAN), |l| (l.x, l.y)))
        .collect()
}

fn lpx_assumed(base: &ParamSet) -> Result<Vec<Sample>> {
    let l = spl_levels(&run(base, &[])?);
    Ok(harmonics(
        "L_px",
        "dB",
        &t::LPX_ASSUMED_DB,
        |i| l[i].0,
        |_| Measure::LevelDb(10.0),
    ))
}

fn lpy_assumed(base: &ParamSet) -> Result<Vec<Sample>> {
    let l = spl_levels(&run(base, &[])?);
    Ok(harmonics(
        "L_py",
        "dB",
        &t::LPY_ASSUMED_DB,
        |i| l[i].1,
        |_| Measure::LevelDb(1.5),
    ))
}

/// L_px with the rig's measured Γ at each torque of Table A.2.
fn lpx_measured_levels(base: &ParamSet) -> Result<Vec<[f64; 5]>> {
    let gamma = TransferFunction::from_csv_text(MEASURED_GAMMA_CSV, "nasa_rig_transfer.csv")?;
    let mut out = Vec::new();
    for (torque, _) in t::LPX_MEASURED_DB {
        let r = run(base, &[format!("operating.torque_nm={torque}")])?;
        let mut l = [0.0; 5];
        for (i, h) in r.harmonics.iter().take(5).enumerate() {
            let a = &h.accel_mps2;
            l[i] = spl_at(&gamma, h.frequency_hz, a.px, a.py)?.x;
        }
        out.push(l);
    }
    Ok(out)
}

fn lpx_measured(base: &ParamSet) -> Result<Vec<Sample>> {
    let levels = lpx_measured_levels(base)?;
    let mut out = Vec::new();
    for ((torque, thesis), l) in t::LPX_MEASURED_DB.iter().zip(&levels) {
        let label = format!("L_px at {torque} N·m");
        // 1 dB more at 90.4 N·m: the thesis's torque step there (+7 dB at ω̄ = 3,
        // the torque-trend check) exceeds the model's load-independent 6.02 dB.
        let tol = if *torque > 90.0 { 11.0 } else { 10.0 };
        out.extend(harmonics(
            &label,
            "dB",
            thesis,
            |i| l[i],
            |_| Measure::LevelDb(tol),
        ));
    }
    Ok(out)
}

fn torque_trend(base: &ParamSet) -> Result<Vec<Sample>> {
    let levels = lpx_measured_levels(base)?;
    let mut out = Vec::new();
    for k in 0..2 {
        let (t0, a) = t::LPX_MEASURED_DB[k];
        let (t1, b) = t::LPX_MEASURED_DB[k + 1];
        let thesis: [f64; 5] = std::array::from_fn(|i| b[i] - a[i]);
        let label = format!("ΔL_px {t0} → {t1} N·m");
        let model = |i: usize| levels[k + 1][i] - levels[k][i];
        out.extend(harmonics(&label, "dB", &thesis, model, |_| {
            Measure::LevelDb(1.5)
        }));
    }
    Ok(out)
}

fn friction_trend(base: &ParamSet) -> Result<Vec<Sample>> {
    let a = spl_levels(&run(base, &[])?);
    let b = spl_levels(&run(base, &["friction.mu0=0.08".to_string()])?);
    let (x, y) = t::MU_DOUBLING_DB;
    let mut out = harmonics(
        "ΔL_px",
        "dB",
        &[x; 5],
        |i| b[i].0 - a[i].0,
        |_| Measure::LevelDb(1.0),
    );
    out.extend(harmonics(
        "ΔL_py",
        "dB",
        &[y; 5],
        |i| b[i].1 - a[i].1,
        |_| Measure::LevelDb(1.0),
    ));
    Ok(out)
}

fn sinusoidal_placement(base: &ParamSet) -> Result<Vec<Sample>> {
    let smooth = spl_levels(&run(base, &[])?);
    let mut out = Vec::new();
    for n in 1..=3usize {
        let r = run(
            base,
            &[
                "undulation.pinion.kind=sinusoidal".to_string(),
                format!("undulation.pinion.harmonic={n}"),
                "undulation.pinion.amplitude_um=1.0".to_string(),
            ],
        )?;
        let l = spl_levels(&r);
        let rise: Vec<f64> = (0..5).map(|i| l[i].0 - smooth[i].0).collect();
        let top = (0..5)
            .max_by(|&i, &j| rise[i].total_cmp(&rise[j]))
            .unwrap_or(0);
        let dh = r.harmonics[n - 1].dh_um;
        out.push(sample(
            format!("harmonic N = {n}: Δh at ω̄ = {n} [µm]"),
            t::SINE_DH_UM[n - 1],
            dh,
            Measure::Micrometre(0.05),
        ));
        out.push(sample(
            format!("harmonic N = {n}: ΔL_px at ω̄ = {n} [dB]"),
            t::SINE_DLPX_DB[n - 1],
            rise[n - 1],
            Measure::LevelDb(3.0),
        ));
        out.push(sample(
            format!("harmonic N = {n}: ω̄ of the largest ΔL_px"),
            n as f64,
            (top + 1) as f64,
            Measure::Harmonic,
        ));
    }
    Ok(out)
}

const STIFFNESS_SHAPE: &str =
    "The thesis took k(t) from LDP (or CALYX); the defaults use the simplified trapezoidal k(t) \
(docs/model.md §3.1), whose harmonics differ in phase and beyond ω̄ = 1 in size. The thesis's own \
LDP and CALYX stiffnesses give L_px 12 dB apart at ω̄ = 3 (Table 6, Section 4.3): that is the \
tolerance's basis (10 dB, what the defaults achieve); the analytical stiffness comes closer (see \
the scores). The damping model moves these rows by less than 2 dB.";

/// Every check, in report order.
pub fn all() -> Vec<CheckSpec> {
    let mut checks = vec![
        CheckSpec {
            title: "6DOF natural frequencies, baseline bearings",
            source: "Section 2.3 text",
            conditions: "LTI, undamped; k_pSx = 23 MN/m, k_pSy = 11.5, k_gSx = k_gSy = 6.9 MN/m; k̄ of the stiffness model",
            why: "The thesis prints no masses or inertias; the preset's m = 0.32 kg, J = 3.71e-4 kg·m² and k̄ = 64.2 MN/m \
reproduce the printed frequencies to 0.1 % (tolerance 0.5 %, the printed resolution). The analytical stiffness has another k̄ \
and moves the torsional modes.",
            compute: modes_baseline,
        },
        CheckSpec {
            title: "6DOF natural frequencies, stiff bearings",
            source: "Section 4.6 text",
            conditions: "LTI, undamped; all four bearing stiffnesses × 20 (k_pSx = 460 MN/m)",
            why: "The thesis says only k_pSx = 460 MN/m; scaling the other three by 20 as well is an assumption (with k_pSx \
alone f_5 would be 4049 Hz, not 4508). The Y modes are sqrt(k/m) alone and sit 0.75 % low: the thesis's stiff-case bearing \
stiffnesses were about 1.5 % above 20 × the baseline (not stated; the baseline Y modes match to 0.01 %, so the mass is not \
the cause); tolerance 1 %.",
            compute: modes_stiff,
        },
        CheckSpec {
            title: "1DOF natural frequency",
            source: "Section 2.3 text",
            conditions: "1DOF LTI, undamped",
            why: "f = sqrt(k̄ (r_bp²/J_p + r_bg²/J_g))/2π with the preset's k̄ and J (not printed by the thesis): 0.3 % above \
the printed 3900 Hz; tolerance 0.5 %.",
            compute: mode_1dof,
        },
        CheckSpec {
            title: "Dynamic transmission error, 6DOF",
            source: "Table 4",
            conditions: "6DOF LTV, smooth flanks, 4875 rpm, 22.6 N·m",
            why: STIFFNESS_SHAPE,
            compute: dte_6dof,
        },
        CheckSpec {
            title: "Dynamic transmission error, 1DOF",
            source: "Table 4",
            conditions: "1DOF LTV, smooth flanks, 4875 rpm, 22.6 N·m",
            why: "As for the 6DOF: the k(t) shape sets the smooth-flank DTE harmonics. Where the thesis prints 0.0 the \
difference is in µm (tolerance 0.1 µm, the printed resolution).",
            compute: dte_1dof,
        },
        CheckSpec {
            title: "Sound pressure along the line of action, assumed Γ",
            source: "Table A.8 (assumed Γ column)",
            conditions: "6DOF LTV, smooth flanks, 4875 rpm, 22.6 N·m, Γ_x = 0.4 Pa/g",
            why: STIFFNESS_SHAPE,
            compute: lpx_assumed,
        },
        CheckSpec {
            title: "Sound pressure off the line of action, assumed Γ",
            source: "Table A.8 (assumed Γ column)",
            conditions: "6DOF LTV, smooth flanks, 4875 rpm, 22.6 N·m, Γ_y = 0.2 Pa/g",
            why: "a_py comes from the friction force μN, which the stiffness shape changes little: within 1.5 dB (integer \
dB table plus 0.5 dB).",
            compute: lpy_assumed,
        },
        CheckSpec {
            title: "Sound pressure along the line of action, measured Γ, three torques",
            source: "Table A.2 (smooth columns)",
            conditions: "6DOF LTV, smooth flanks, 4875 rpm, 22.6/45.2/90.4 N·m, the rig's Γ (launch-configs/nasa_rig_transfer.csv)",
            why: "The measured Γ file was inferred from Table A.8 (measured minus assumed), so at 22.6 N·m these rows repeat \
the assumed-Γ differences; at 45.2 and 90.4 N·m they add the torque trend. Same stiffness-shape reason and 10 dB \
tolerance as Table A.8; 11 dB at 90.4 N·m, where the thesis's load-dependent LDP stiffness adds 1 dB at ω̄ = 3 that \
the model's load-independent stiffness cannot (see the torque trend).",
            compute: lpx_measured,
        },
        CheckSpec {
            title: "Torque trend: dB per doubling of torque",
            source: "Table A.2 (differences of printed levels); Section 5.2 (\"almost 6 dB\")",
            conditions: "6DOF LTV (default), smooth flanks, 4875 rpm, measured Γ",
            why: "The model is linear with a load-independent stiffness, so every level rises 20 log10 2 = 6.02 dB. The \
thesis's 5-7 dB steps are differences of integer dB (±1 dB) and reflect LDP's slightly load-dependent k(t); tolerance \
1.5 dB.",
            compute: torque_trend,
        },
        CheckSpec {
            title: "Friction trend: doubling μ_o (0.04 → 0.08)",
            source: "Section 5.2 text",
            conditions: "6DOF LTV (default), smooth flanks, 4875 rpm, 22.6 N·m, Coulomb friction",
            why: "a_py ∝ μN, so L_py rises by about 6 dB; L_px barely moves (the friction torque changes the mesh force by \
μ tan α_w). The thesis prints the trend in words; tolerance 1 dB.",
            compute: friction_trend,
        },
        CheckSpec {
            title: "Sinusoidal undulation: harmonic placement",
            source: "Table A.5 (Δh), Table A.7 (ΔL_px, assumed Γ)",
            conditions: "6DOF LTV, pinion sinusoidal undulation of harmonic N = 1, 2, 3 (the thesis's 2π285, 2π567, 2π857), H_p = 1.0 µm, φ = 0.5 rad, 22.6 N·m",
            why: "Δh is a pure sine at ω̄ = N by construction (docs/model.md §4.2). ΔL_px is the coherent sum of the \
undulation response with the smooth-flank one, so it depends on their relative phase and thus on the k(t) shape; \
tolerance 3 dB. The largest rise must be at ω̄ = N.",
            compute: sinusoidal_placement,
        },
    ];
    // Tables A.9–A.11 follow Table A.8's assumed-Γ checks.
    let at = checks
        .iter()
        .position(|c| c.source.starts_with("Table A.2"))
        .unwrap_or(checks.len());
    checks.splice(at..at, super::speeds::all());
    checks
}

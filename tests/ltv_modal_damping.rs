//! The thesis's damping (eq. 29) as an option of the LTV models:
//! `analysis.damping = modal` builds one constant damping matrix from the
//! mean-stiffness modes with ζ_r on every mode (docs/model.md §7).

use gearnoise::analysis::{analyze, AnalysisReport, HarmonicRow};
use gearnoise::config::ParamSet;
use gearnoise::dynamics::Method;

fn report(sets: &[&str], method: Method) -> AnalysisReport {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    analyze(&p, method).unwrap()
}

type Pick = fn(&HarmonicRow) -> f64;
const PICKS: [Pick; 4] = [
    |h| h.accel_mps2.px,
    |h| h.accel_mps2.py,
    |h| h.accel_mps2.gx,
    |h| h.dte_um,
];

/// Largest relative difference of the picked amplitudes over the harmonics,
/// relative to the largest amplitude of each pick in `b`.
fn gap(a: &AnalysisReport, b: &AnalysisReport) -> f64 {
    let mut worst: f64 = 0.0;
    for pick in PICKS {
        let scale = b.harmonics.iter().map(pick).fold(0.0, f64::max);
        if scale == 0.0 {
            continue;
        }
        for (x, y) in a.harmonics.iter().zip(&b.harmonics) {
            worst = worst.max((pick(x) - pick(y)).abs() / scale);
        }
    }
    worst
}

#[test]
fn modal_damping_applies_to_the_6dof_ltv() {
    let physical = report(&[], Method::Shooting);
    let modal = report(&["analysis.damping=modal"], Method::Shooting);
    assert!(
        gap(&modal, &physical) > 0.01,
        "modal damping changed nothing"
    );
    // ζ_r scales the damping: a different ratio gives a different response.
    let lighter = report(
        &[
            "analysis.damping=modal",
            "analysis.modal_damping_ratio=0.02",
        ],
        Method::Shooting,
    );
    assert!(gap(&lighter, &modal) > 0.01);
}

#[test]
fn frozen_ltv_with_modal_damping_equals_the_lti_with_modal_damping() {
    for (ltv, lti) in [("6dof-ltv", "6dof-lti"), ("1dof-ltv", "1dof-lti")] {
        let common = [
            "analysis.damping=modal",
            "undulation.pinion.kind=sinusoidal",
            "undulation.pinion.amplitude_um=0.5",
        ];
        let (m_ltv, m_lti) = (
            format!("analysis.model={ltv}"),
            format!("analysis.model={lti}"),
        );
        let mut a = common.to_vec();
        a.extend([
            m_ltv.as_str(),
            "analysis.freeze=[stiffness, friction, moment_arm]",
        ]);
        let mut b = common.to_vec();
        b.push(m_lti.as_str());
        let (x, y) = (report(&a, Method::Shooting), report(&b, Method::Shooting));
        let g = gap(&x, &y);
        assert!(g < 1e-6, "{ltv} frozen vs {lti}, modal: {g:e}");
    }
}

#[test]
fn modal_ltv_shooting_agrees_with_the_transient() {
    let sets = ["analysis.damping=modal", "undulation.pinion.kind=periodic"];
    let a = report(&sets, Method::Shooting);
    let b = report(&sets, Method::Transient);
    let g = gap(&a, &b);
    assert!(g < 1e-4, "shooting vs transient: {g:e}");
}

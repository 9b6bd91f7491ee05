//! Classical fourth-order Runge–Kutta step of the equations of motion, shared
//! by the periodic solvers and the transient simulator.

use super::coefficients::MeshCoefficients;
use super::equations::{motion, State, DOF};
use super::system::GearSystem;

/// Coefficients and pinion torque at one stage time of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StagePoint {
    pub coeffs: MeshCoefficients,
    /// Pinion torque T_p, N·m.
    pub torque_nm: f64,
}

type Derivative = ([f64; DOF], [f64; DOF]);

fn derivative(system: &GearSystem, at: &StagePoint, s: &State, forcing: bool) -> Derivative {
    let m = motion(system, &at.coeffs, s, at.torque_nm, forcing);
    (s.vel, m.acc)
}

fn shifted(s: &State, d: &Derivative, a: f64) -> State {
    let mut r = *s;
    for i in 0..DOF {
        r.pos[i] += a * d.0[i];
        r.vel[i] += a * d.1[i];
    }
    r
}

/// Advance every column by `h` seconds with the stage points at the step's
/// start, middle and end. `forced[j]` says whether column j carries the torque
/// and the excitation (false: the homogeneous system, for monodromy columns).
pub fn rk4_step(
    system: &GearSystem,
    points: [&StagePoint; 3],
    h: f64,
    cols: &mut [State],
    forced: &[bool],
) {
    let [p0, p1, p2] = points;
    for (s, &f) in cols.iter_mut().zip(forced) {
        let k1 = derivative(system, p0, s, f);
        let k2 = derivative(system, p1, &shifted(s, &k1, 0.5 * h), f);
        let k3 = derivative(system, p1, &shifted(s, &k2, 0.5 * h), f);
        let k4 = derivative(system, p2, &shifted(s, &k3, h), f);
        for i in 0..DOF {
            s.pos[i] += h / 6.0 * (k1.0[i] + 2.0 * k2.0[i] + 2.0 * k3.0[i] + k4.0[i]);
            s.vel[i] += h / 6.0 * (k1.1[i] + 2.0 * k2.1[i] + 2.0 * k3.1[i] + k4.1[i]);
        }
    }
}

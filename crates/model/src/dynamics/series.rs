//! Taylor-series steps of the 6DOF LTV model with linear coefficient pieces
//! (docs/model.md §6, §8.5; the model class of [`super::peer::LinearSegments`]:
//! simplified stiffness, Coulomb or no friction, smooth flanks, physical
//! damping, no contact loss).
//!
//! Between two events the pair stiffnesses k_i and moment arms X_pi are linear
//! in the cycle phase τ̄, μ_i is constant, c_i = (3.6) × k_i, and over a block
//! τ̄ is a polynomial of degree ≤ 2 in time (held or linearly ramped speed).
//! With σ = τ/h ∈ [0, 1] the step's scaled time, the equations of motion
//! (6.4)–(6.9) in the elastic coordinates z = [y_p, x_p, ξ, x_g, y_g] are
//!
//!   z'' = h² M⁻¹ (F(σ) − C_b z'/h − K_b z) − h² g (K(σ), F(σ), P(σ)) s(σ),
//!   s = δ + (β/h) δ',  δ = ξ + x_p − x_g,
//!
//! with K = Σ k_i (degree 2 in σ), F = Σ μ_i k_i (2), P = Σ μ_i X_pi k_i (4).
//! Writing z(σ) = Σ_k Z_k σ^k, order k of these equations gives Z_{k+2} from
//! Z_0 … Z_{k+1}: a recurrence costing about one right-hand side per order.
//! A step of order p is accurate to ~(ω h)^(p+1)/(p+1)! for a mode of ω rad/s,
//! so [`ORDER`] = 20 steps ~3 rad of the fastest mode at ~1e-10, where RK4
//! needs ~0.1 rad per step for the same local error. Dense output: the
//! polynomial itself, at any σ of the step.

use super::coefficients::{EffectivePair, MeshCoefficients};
use super::equations::{State, DOF, XI, X_G, X_P, Y_G, Y_P};
use super::lti::modes::SixDofModes;
use super::peer::{Constants, LinearSegments, Segment};
use super::system::GearSystem;
use crate::excitation::Coordinate;
use crate::gear::MAX_PAIRS;
use std::f64::consts::PI;

/// Series order p: terms up to σ^p.
pub(super) const ORDER: usize = 16;

/// ω h of the fastest mode per step at [`ORDER`] (local error ~3^21/21! ≈ 2e-10).
pub(super) const OMEGA_STEP: f64 = 2.4;

/// The drive at a step's start: phase law and torque.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepDrive {
    /// Cycle phase τ̄ (relative to the cycle the segment belongs to), cycles.
    pub tau: f64,
    /// dΦ/dt, cycles/s, and d²Φ/dt², cycles/s².
    pub mesh_rate: f64,
    pub mesh_accel: f64,
    /// T_p, N·m, and dT_p/dt, N·m/s.
    pub torque: f64,
    pub torque_rate: f64,
}

/// The summed mesh terms of one step as polynomials in σ.
#[derive(Debug, Clone, Copy)]
struct StepPolys {
    /// K = Σ k_i, N/m.
    k: [f64; 3],
    /// F = Σ μ_i k_i, N/m.
    f: [f64; 3],
    /// P = Σ μ_i X_pi k_i, N.
    p: [f64; 5],
    /// T_p, N·m.
    torque: [f64; 2],
}

impl StepPolys {
    fn new(c: &Constants, seg: &Segment, d: &StepDrive, h: f64) -> Self {
        let tb = [d.tau, d.mesh_rate * h, 0.5 * d.mesh_accel * h * h];
        let mut out = StepPolys {
            k: [0.0; 3],
            f: [0.0; 3],
            p: [0.0; 5],
            torque: [d.torque, d.torque_rate * h],
        };
        for i in 0..c.slots {
            let k = [
                seg.k0[i] + seg.k1[i] * tb[0],
                seg.k1[i] * tb[1],
                seg.k1[i] * tb[2],
            ];
            let x = [
                seg.x0[i] + c.base_pitch * tb[0],
                c.base_pitch * tb[1],
                c.base_pitch * tb[2],
            ];
            let mu = seg.mu[i];
            for (m, &km) in k.iter().enumerate() {
                out.k[m] += km;
                out.f[m] += mu * km;
                for (n, &xn) in x.iter().enumerate() {
                    out.p[m + n] += mu * km * xn;
                }
            }
        }
        out
    }
}

/// The Taylor series of one step: z(σ) = Σ_k Z_k σ^k, Z_k = z^(k)(0) h^k / k!.
#[derive(Debug, Clone)]
pub(super) struct StepSeries {
    /// Z_k (m), order by order: `z[k][j]` for elastic coordinate j.
    z: [[f64; DOF]; ORDER + 1],
    /// Step length, s.
    h: f64,
}

impl StepSeries {
    /// The series of a step of `h` s in `seg` from `start` under drive `d`.
    pub(super) fn new(
        c: &Constants,
        seg: &Segment,
        sine: Option<&CommonSine>,
        d: &StepDrive,
        start: &State,
        h: f64,
    ) -> Self {
        let polys = StepPolys::new(c, seg, d, h);
        let (beta, h2, inv_h) = (c.damping_per_k / h, h * h, 1.0 / h);
        // e + β ė of the excitation, per order.
        let mut excitation = [0.0; ORDER + 1];
        if let Some(sine) = sine {
            let e = sine.series(d, h);
            for k in 0..ORDER {
                excitation[k] = e[k] + beta * (k + 1) as f64 * e[k + 1];
            }
        }
        let mut z = [[0.0; DOF]; ORDER + 1];
        z[0] = start.pos;
        z[1] = start.vel.map(|v| v * h);
        let delta = |z: &[[f64; DOF]; ORDER + 1], k: usize| z[k][XI] + z[k][X_P] - z[k][X_G];
        let ratio = c.rbg / c.rbp;
        // s(σ) coefficients so far.
        let mut s = [0.0; ORDER + 1];
        let mut delta_next = delta(&z, 0);
        for k in 0..ORDER - 1 {
            let delta_k = delta_next;
            delta_next = delta(&z, k + 1);
            s[k] = delta_k + beta * (k + 1) as f64 * delta_next - excitation[k];
            let conv = |poly: &[f64]| {
                let mut acc = 0.0;
                for (m, cm) in poly.iter().enumerate().take(k + 1) {
                    acc += cm * s[k - m];
                }
                acc
            };
            let (sn, sf, sxp) = (conv(&polys.k), conv(&polys.f), conv(&polys.p));
            let sxg = c.line * sf - sxp;
            let tq = if k < 2 { polys.torque[k] } else { 0.0 };
            let vel = |j: usize| (k + 1) as f64 * z[k + 1][j] * inv_h;
            let theta_p = (tq - c.rbp * sn - sxp) * c.inv[2];
            let theta_g = (-tq * ratio + c.rbg * sn + sxg) * c.inv[3];
            let scale = h2 / ((k + 1) * (k + 2)) as f64;
            let acc = [
                (-c.c[0] * vel(Y_P) - c.k[0] * z[k][Y_P] - sf) * c.inv[0],
                (-c.c[1] * vel(X_P) - c.k[1] * z[k][X_P] - sn) * c.inv[0],
                c.rbp * theta_p - c.rbg * theta_g,
                (-c.c[2] * vel(X_G) - c.k[2] * z[k][X_G] + sn) * c.inv[1],
                (-c.c[3] * vel(Y_G) - c.k[3] * z[k][Y_G] + sf) * c.inv[1],
            ];
            z[k + 2] = acc.map(|a| a * scale);
        }
        StepSeries { z, h }
    }

    /// The state at σ ∈ [0, 1] of the step (Horner's scheme).
    #[inline]
    pub(super) fn state_at(&self, sigma: f64) -> State {
        let z = &self.z;
        let mut pos = z[ORDER];
        let mut vel = z[ORDER].map(|v| v * ORDER as f64);
        for k in (1..ORDER).rev() {
            let kf = k as f64;
            for j in 0..DOF {
                pos[j] = pos[j] * sigma + z[k][j];
                vel[j] = vel[j] * sigma + kf * z[k][j];
            }
        }
        let inv_h = 1.0 / self.h;
        State {
            pos: std::array::from_fn(|j| pos[j] * sigma + z[0][j]),
            vel: vel.map(|v| v * inv_h),
        }
    }

    /// The state at the step's end (σ = 1).
    pub(super) fn end(&self) -> State {
        let (mut pos, mut vel) = ([0.0; DOF], [0.0; DOF]);
        for (k, zk) in self.z.iter().enumerate().rev() {
            for j in 0..DOF {
                pos[j] += zk[j];
                vel[j] += k as f64 * zk[j];
            }
        }
        let inv_h = 1.0 / self.h;
        State {
            pos,
            vel: vel.map(|v| v * inv_h),
        }
    }
}

/// What the Taylor-series path needs of a system: its linear coefficient
/// pieces and the longest step.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SeriesModel {
    pub(super) lin: LinearSegments,
    /// The flanks' excitation (None: smooth flanks).
    pub(super) sine: Option<CommonSine>,
    /// Longest step, s: [`OMEGA_STEP`] over the fastest undamped mode at the
    /// cycle's largest mesh stiffness (with 10 % margin).
    pub(super) max_step: f64,
}

impl SeriesModel {
    /// The model of `system`, if it is of the class this path integrates.
    pub(super) fn new(system: &GearSystem) -> Option<Self> {
        let lin = LinearSegments::new(system).ok()?;
        let sine = CommonSine::of(system).ok()?;
        let omega = fastest_mode(system, &lin);
        (omega.is_finite() && omega > 0.0).then(|| SeriesModel {
            max_step: OMEGA_STEP / (1.1 * omega),
            lin,
            sine,
        })
    }

    /// The coefficients at cycle phase `tau` of `segment` and mesh rate
    /// `rate` (cycles/s), in the form the equations of motion take, with the
    /// net Δh = e and the loaded static transmission error W/Σk_i + e when `report`.
    pub(super) fn coefficients(
        &self,
        segment: usize,
        tau: f64,
        rate: f64,
        torque_nm: f64,
        report: bool,
    ) -> MeshCoefficients {
        let (e, e_rate) = self.sine.map_or((0.0, 0.0), |s| s.at(tau, rate));
        let c = &self.lin.c;
        let seg = &self.lin.segments[segment];
        let mut out = MeshCoefficients {
            pairs: [EffectivePair::default(); MAX_PAIRS],
            count: c.slots,
            net_dh: 0.0,
            ste: 0.0,
        };
        let mut total = 0.0;
        for (i, p) in out.pairs.iter_mut().enumerate().take(c.slots) {
            let k = seg.k0[i] + seg.k1[i] * tau;
            let arm_p = seg.x0[i] + c.base_pitch * tau;
            *p = EffectivePair {
                k,
                c: c.damping_per_k * k,
                mu: seg.mu[i],
                arm_p,
                arm_g: c.line - arm_p,
                e,
                e_rate,
            };
            total += k;
        }
        if report && total > 0.0 {
            out.net_dh = e;
            out.ste = torque_nm / c.rbp / total + e;
        }
        out
    }
}

/// ω (rad/s) of the fastest undamped mode of M q̈ + (K_b + k v vᵀ) q = 0 with
/// k the largest Σk_i of the cycle (docs/model.md §7: the LTI's natural
/// frequencies at that stiffness, [`SixDofModes::at_stiffness`]).
fn fastest_mode(system: &GearSystem, lin: &LinearSegments) -> f64 {
    let c = &lin.c;
    let mut k_max: f64 = 0.0;
    for (j, seg) in lin.segments.iter().enumerate() {
        for tau in [lin.bounds[j], lin.bounds[j + 1]] {
            let total: f64 = (0..c.slots).map(|i| seg.k0[i] + seg.k1[i] * tau).sum();
            k_max = k_max.max(total);
        }
    }
    SixDofModes::at_stiffness(system, k_max).omega[5]
}

/// An excitation every pair in contact sees alike, a mesh-harmonic sine:
/// Δh_i = e(Φ) = a sin(2πNΦ) + b cos(2πNΦ), m (docs/model.md §4: the
/// `sinusoidal` kind, on either gear; e_i = Δh_i of §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CommonSine {
    /// N, the mesh harmonic.
    harmonic: f64,
    /// a, b, m.
    a: f64,
    b: f64,
}

impl CommonSine {
    /// The sine of `system`'s surfaces: Ok(None) for smooth flanks, Err where
    /// some pair's Δh_i is not such a sine (checked against the mesh model).
    fn of(system: &GearSystem) -> Result<Option<Self>, ()> {
        let mesh = &system.mesh;
        let pair = &mesh.pair;
        let mut harmonic = None;
        for surface in [&mesh.pinion_surface, &mesh.gear_surface] {
            if surface.is_smooth() {
                continue;
            }
            if !surface.is_uniform() || surface.coordinate() != Coordinate::Roll {
                return Err(());
            }
            let n = surface.wavenumber().ok_or(())? * pair.base_pitch / (2.0 * PI);
            if (n - n.round()).abs() > 1e-9
                || n.round() < 1.0
                || harmonic.is_some_and(|h| h != n.round())
            {
                return Err(());
            }
            harmonic = Some(n.round());
        }
        let Some(harmonic) = harmonic else {
            return Ok(None);
        };
        // Fit at two phases a quarter of the harmonic's period apart, then
        // check every pair in contact, Δh and its rate, over three cycles.
        let omega = 100.0;
        let first = |phase: f64| {
            let inst = mesh.evaluate(phase, omega, 0.0);
            inst.slots().iter().find(|p| p.in_contact).map(|p| p.dh)
        };
        let phase1 = 0.1;
        let theta1 = 2.0 * PI * harmonic * phase1;
        let (e1, e2) = (
            first(phase1).ok_or(())?,
            first(phase1 + 0.25 / harmonic).ok_or(())?,
        );
        let (sin1, cos1) = theta1.sin_cos();
        let sine = CommonSine {
            harmonic,
            a: e1 * sin1 + e2 * cos1,
            b: e1 * cos1 - e2 * sin1,
        };
        let tol = 1e-9 * (sine.a.abs() + sine.b.abs()) + 1e-18;
        let rate = pair.mesh_rate(omega);
        for cycle in [0.0, 5.0, 11.0] {
            for m in 0..16 {
                let phase = cycle + (m as f64 + 0.37) / 16.0;
                let (e, e_rate) = sine.at(phase, rate);
                let inst = mesh.evaluate(phase, omega, 0.0);
                for p in inst.slots().iter().filter(|p| p.in_contact) {
                    if (p.dh - e).abs() > tol
                        || (p.dh_rate - e_rate).abs() > tol * 2.0 * PI * harmonic * rate
                    {
                        return Err(());
                    }
                }
            }
        }
        Ok(Some(sine))
    }

    /// e (m) and ė (m/s) at mesh phase `phase` (cycles) and mesh rate `rate` (cycles/s).
    pub(super) fn at(&self, phase: f64, rate: f64) -> (f64, f64) {
        let w = 2.0 * PI * self.harmonic;
        let (sin, cos) = (w * phase).sin_cos();
        (
            self.a * sin + self.b * cos,
            w * rate * (self.a * cos - self.b * sin),
        )
    }

    /// The Taylor coefficients in σ of e over a step of `h` s under drive
    /// `d`, through order [`ORDER`]: with θ(σ) = 2πN τ̄(σ) = θ0 + θ1 σ + θ2 σ²,
    /// (sin θ)' = θ' cos θ and (cos θ)' = −θ' sin θ give
    /// (k+1) S_{k+1} = θ1 C_k + 2θ2 C_{k−1} and (k+1) C_{k+1} = −θ1 S_k − 2θ2 S_{k−1}.
    fn series(&self, d: &StepDrive, h: f64) -> [f64; ORDER + 1] {
        let w = 2.0 * PI * self.harmonic;
        let (t1, t2) = (w * d.mesh_rate * h, w * 0.5 * d.mesh_accel * h * h);
        let (mut sin, mut cos) = ([0.0; ORDER + 1], [0.0; ORDER + 1]);
        (sin[0], cos[0]) = (w * d.tau).sin_cos();
        for k in 0..ORDER {
            let (c1, s1) = if k > 0 {
                (cos[k - 1], sin[k - 1])
            } else {
                (0.0, 0.0)
            };
            let inv = 1.0 / (k + 1) as f64;
            sin[k + 1] = (t1 * cos[k] + 2.0 * t2 * c1) * inv;
            cos[k + 1] = -(t1 * sin[k] + 2.0 * t2 * s1) * inv;
        }
        std::array::from_fn(|k| self.a * sin[k] + self.b * cos[k])
    }
}

//! Taylor-series steps of the 6DOF LTV model with linear coefficient pieces
//! (docs/model.md §6, §8.5; the model class of [`super::peer::LinearSegments`]:
//! simplified stiffness, Coulomb or no friction, physical damping, no contact
//! loss; flanks smooth or with a mesh-harmonic sine every pair sees alike,
//! [`CommonSine`]).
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
//! Z_k, Z_{k+1} and the mesh terms of the orders up to k: a recurrence costing
//! about one right-hand side per order. A step of order p is accurate to
//! ~(ω h)^(p+1)/(p+1)! for a mode of ω rad/s, so [`ORDER`] = 16 steps
//! [`OMEGA_STEP`] = 3.0 rad of the fastest mode at ~4e-7, where RK4 needs
//! ~0.1 rad per step for a local error of that size. Dense
//! output: every output channel (accelerations, bearing and mesh forces, the
//! DTE) is a polynomial of the step too, made with the state's, and a sample
//! is one Horner evaluation of it at its σ.

use super::equations::{Channel, Outputs, State, CHANNELS, DOF, XI, X_G, X_P, Y_G, Y_P};
use super::lti::modes::SixDofModes;
use super::peer::{Constants, LinearSegments, Segment};
use super::system::GearSystem;
use crate::excitation::Coordinate;
use std::f64::consts::PI;

/// Series order p: the output channels' terms up to σ^p (the state's up to
/// σ^(p+2), which the accelerations of order p need).
pub(super) const ORDER: usize = 16;

/// ω h of the fastest mode per step at [`ORDER`] (local error ~3^17/17! ≈ 4e-7).
pub(super) const OMEGA_STEP: f64 = 3.0;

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

/// A segment's mesh terms summed over its pairs, as polynomials in its cycle
/// phase τ̄: with k_i = k0_i + k1_i τ̄ and X_pi = x0_i + p_b τ̄,
/// Σ k_i = k0 + k1 τ̄, Σ μ_i k_i = f0 + f1 τ̄ and Σ μ_i X_pi k_i = p0 + p1 τ̄ + p2 τ̄².
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SegmentSums {
    /// N/m, N/m per cycle.
    k: [f64; 2],
    f: [f64; 2],
    /// N, N per cycle, N per cycle².
    p: [f64; 3],
}

impl SegmentSums {
    fn new(c: &Constants, seg: &Segment) -> Self {
        let mut out = SegmentSums {
            k: [0.0; 2],
            f: [0.0; 2],
            p: [0.0; 3],
        };
        for i in 0..c.slots {
            let (k0, k1, mu, x0) = (seg.k0[i], seg.k1[i], seg.mu[i], seg.x0[i]);
            out.k[0] += k0;
            out.k[1] += k1;
            out.f[0] += mu * k0;
            out.f[1] += mu * k1;
            out.p[0] += mu * k0 * x0;
            out.p[1] += mu * (k0 * c.base_pitch + k1 * x0);
            out.p[2] += mu * k1 * c.base_pitch;
        }
        out
    }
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
    /// The segment's sums at τ̄(σ) = t0 + t1 σ + t2 σ² of a step of `h` s.
    fn new(sums: &SegmentSums, d: &StepDrive, h: f64) -> Self {
        let [t0, t1, t2] = [d.tau, d.mesh_rate * h, 0.5 * d.mesh_accel * h * h];
        let line = |[a0, a1]: [f64; 2]| [a1.mul_add(t0, a0), a1 * t1, a1 * t2];
        // τ̄(σ)² = t0² + 2 t0 t1 σ + (t1² + 2 t0 t2) σ² + 2 t1 t2 σ³ + t2² σ⁴.
        let [p0, p1, p2] = sums.p;
        StepPolys {
            k: line(sums.k),
            f: line(sums.f),
            p: [
                p2.mul_add(t0 * t0, p1.mul_add(t0, p0)),
                (p1 + 2.0 * p2 * t0) * t1,
                p2.mul_add(t1.mul_add(t1, 2.0 * t0 * t2), p1 * t2),
                2.0 * p2 * t1 * t2,
                p2 * t2 * t2,
            ],
            torque: [d.torque, d.torque_rate * h],
        }
    }
}

/// Terms Z_0 … Z_{TERMS−1} of a step's state series: the output series run
/// to σ^[`ORDER`], and the accelerations of order k need Z_{k+2}.
const TERMS: usize = ORDER + 3;

/// 1/((k+1)(k+2)): Z_{k+2} = z̈_k h² / ((k+1)(k+2)).
const INV_PAIR_PRODUCT: [f64; ORDER + 1] = {
    let mut out = [0.0; ORDER + 1];
    let mut k = 0;
    while k <= ORDER {
        out[k] = 1.0 / ((k + 1) * (k + 2)) as f64;
        k += 1;
    }
    out
};

/// The Taylor series of one step: z(σ) = Σ_k Z_k σ^k, Z_k = z^(k)(0) h^k / k!,
/// and every output channel of (6.10)–(6.14) as a polynomial in σ.
#[derive(Debug, Clone, Default)]
pub(super) struct StepSeries {
    /// Z_k (m), order by order: `z[k][j]` for elastic coordinate j.
    z: [[f64; DOF]; TERMS],
    /// The outputs' σ^k coefficients, `out[k][channel]`, in the channels'
    /// units ([`Channel`]); the loaded STE is not a polynomial and is made at
    /// each sample ([`StepSeries::outputs_at`]).
    out: [[f64; CHANNELS]; ORDER + 1],
    /// K(σ) = Σ k_i, N/m.
    stiffness: [f64; 3],
    /// Step length, s.
    h: f64,
}

impl StepSeries {
    /// Make the series of a step of `h` s in a segment with `sums` from
    /// `start` under drive `d`; with `reports` the net Δh channel is kept
    /// (else zero, as the other paths' coefficients without a report).
    ///
    /// Order k of the equations of motion gives the accelerations z̈_k from
    /// Z_k, Z_{k+1} and the mesh term s_0 … s_k. Only s_k depends on the
    /// order just made (through δ_{k+1}), and z̈_k is linear in it, so each
    /// order is split into the part of the lower orders (`rest`) and a gain
    /// per step times s_k: the chain from one order to the next is then two
    /// fused multiply-adds (s_k from δ_{k+1}, δ_{k+2} from s_k), and the rest
    /// of an order's work runs beside it.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fill(
        &mut self,
        c: &Constants,
        sums: &SegmentSums,
        sine: Option<&CommonSine>,
        d: &StepDrive,
        start: &State,
        h: f64,
        reports: bool,
    ) {
        let polys = StepPolys::new(sums, d, h);
        let (beta, inv_h, h2) = (c.damping_per_k / h, 1.0 / h, h * h);
        let e = sine.map_or([0.0; TERMS], |sine| sine.series(d, h));
        let delta = |zk: &[f64; DOF]| zk[XI] + zk[X_P] - zk[X_G];
        // z̈_k's response to s_k, and θ̈_p's and θ̈_g's, per unit of s_k.
        let (k0, f0, p0) = (polys.k[0], polys.f[0], polys.p[0]);
        let gain_tp = -(c.rbp * k0 + p0) * c.inv[2];
        let gain_tg = (c.rbg * k0 + c.line * f0 - p0) * c.inv[3];
        let gain = [
            -f0 * c.inv[0],
            -k0 * c.inv[0],
            c.rbp * gain_tp - c.rbg * gain_tg,
            k0 * c.inv[1],
            f0 * c.inv[1],
        ];
        let gain_delta = gain[XI] + gain[X_P] - gain[X_G];
        let ratio = c.rbg / c.rbp;
        // Z_k and Z_{k+1}; s_{k−1} … s_{k−4} (zero below order 0); the
        // torque's terms still to come.
        let (mut z0, mut z1) = (start.pos, start.vel.map(|v| v * h));
        (self.z[0], self.z[1]) = (z0, z1);
        let mut past = [0.0; 4];
        let mut torque = polys.torque;
        let (mut delta_k, mut delta_next) = (delta(&z0), delta(&z1));
        for k in 0..=ORDER {
            // The mesh sums Σ poly_m s_{k−m} over the orders below k.
            let [s1, s2, s3, s4] = past;
            let rn = polys.k[1].mul_add(s1, polys.k[2] * s2);
            let rf = polys.f[1].mul_add(s1, polys.f[2] * s2);
            let rp = polys.p[3].mul_add(s3, polys.p[4] * s4);
            let rp = polys.p[1].mul_add(s1, polys.p[2].mul_add(s2, rp));
            let tq = torque[0];
            torque = [torque[1], 0.0];
            let kf = (k + 1) as f64;
            let vel: [f64; DOF] = std::array::from_fn(|j| kf * inv_h * z1[j]);
            let tp = (tq - c.rbp * rn - rp) * c.inv[2];
            let tg = (c.rbg * rn + c.line * rf - rp - tq * ratio) * c.inv[3];
            let bearing = |i: usize, j: usize, load: f64| {
                (-c.c[i]).mul_add(vel[j], (-c.k[i]).mul_add(z0[j], load))
            };
            let rest = [
                bearing(0, Y_P, -rf) * c.inv[0],
                bearing(1, X_P, -rn) * c.inv[0],
                c.rbp * tp - c.rbg * tg,
                bearing(2, X_G, rn) * c.inv[1],
                bearing(3, Y_G, rf) * c.inv[1],
            ];
            let excitation = (beta * kf).mul_add(e[k + 1], e[k]);
            let sk = (beta * kf).mul_add(delta_next, delta_k - excitation);
            let acc: [f64; DOF] = std::array::from_fn(|j| gain[j].mul_add(sk, rest[j]));
            let scale = h2 * INV_PAIR_PRODUCT[k];
            let z2 = acc.map(|a| a * scale);
            self.z[k + 2] = z2;
            let row = &mut self.out[k];
            row[Channel::Dh as usize] = if reports { e[k] } else { 0.0 };
            row[Channel::Ste as usize] = 0.0;
            row[Channel::Dte as usize] = delta_k;
            row[Channel::AccelPx as usize] = c.rbp.mul_add(gain_tp.mul_add(sk, tp), acc[X_P]);
            row[Channel::AccelPy as usize] = acc[Y_P];
            row[Channel::AccelGx as usize] = c.rbg.mul_add(gain_tg.mul_add(sk, tg), acc[X_G]);
            row[Channel::AccelGy as usize] = acc[Y_G];
            let force = |i: usize, j: usize| c.k[i].mul_add(z0[j], c.c[i] * vel[j]);
            row[Channel::BearingPx as usize] = force(1, X_P);
            row[Channel::BearingPy as usize] = force(0, Y_P);
            row[Channel::BearingGx as usize] = force(2, X_G);
            row[Channel::BearingGy as usize] = force(3, Y_G);
            row[Channel::MeshForce as usize] = k0.mul_add(sk, rn);
            // The next order's δ = ξ + x_p − x_g, straight from s_k.
            delta_k = delta_next;
            let rest_delta = rest[XI] + rest[X_P] - rest[X_G];
            delta_next = gain_delta.mul_add(sk, rest_delta) * scale;
            past = [sk, s1, s2, s3];
            (z0, z1) = (z1, z2);
        }
        self.stiffness = polys.k;
        self.h = h;
    }

    /// The outputs at σ ∈ [0, 1] of the step (Horner's scheme), as
    /// [`super::equations::outputs`] gives them; with `reports` the loaded STE
    /// W/K + Δh at pinion torque `torque_nm` (N·m) and the net Δh.
    #[inline]
    pub(super) fn outputs_at(
        &self,
        c: &Constants,
        sigma: f64,
        torque_nm: f64,
        reports: bool,
    ) -> Outputs {
        let mut y = self.out[ORDER];
        for row in self.out[..ORDER].iter().rev() {
            for (v, r) in y.iter_mut().zip(row) {
                *v = v.mul_add(sigma, *r);
            }
        }
        if reports {
            let [k0, k1, k2] = self.stiffness;
            let total = k2.mul_add(sigma, k1).mul_add(sigma, k0);
            if total > 0.0 {
                y[Channel::Ste as usize] = torque_nm / c.rbp / total + y[Channel::Dh as usize];
            } else {
                y[Channel::Dh as usize] = 0.0;
            }
        }
        y
    }

    /// The state at the step's end (σ = 1).
    pub(super) fn end(&self) -> State {
        let (mut pos, mut vel) = ([0.0; DOF], [0.0; DOF]);
        for (k, zk) in self.z.iter().enumerate().rev() {
            for j in 0..DOF {
                pos[j] += zk[j];
                vel[j] = (k as f64).mul_add(zk[j], vel[j]);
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
/// pieces and the longest step in each.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SeriesModel {
    pub(super) lin: LinearSegments,
    /// Per segment of `lin`: its mesh sums.
    pub(super) sums: Vec<SegmentSums>,
    /// The flanks' excitation (None: smooth flanks).
    pub(super) sine: Option<CommonSine>,
    /// Per segment: the longest step, s, [`OMEGA_STEP`] over the fastest
    /// undamped mode at the segment's largest mesh stiffness (with 10 % margin).
    pub(super) max_step: Vec<f64>,
}

impl SeriesModel {
    /// The model of `system`, if it is of the class this path integrates.
    pub(super) fn new(system: &GearSystem) -> Option<Self> {
        let lin = LinearSegments::new(system).ok()?;
        let sine = CommonSine::of(system).ok()?;
        let sums: Vec<SegmentSums> = lin
            .segments
            .iter()
            .map(|seg| SegmentSums::new(&lin.c, seg))
            .collect();
        let mut max_step = Vec::with_capacity(sums.len());
        for (j, sum) in sums.iter().enumerate() {
            let omega = fastest_mode(system, sum, [lin.bounds[j], lin.bounds[j + 1]]);
            if !(omega.is_finite() && omega > 0.0) {
                return None;
            }
            max_step.push(OMEGA_STEP / (1.1 * omega));
        }
        Some(SeriesModel {
            lin,
            sums,
            sine,
            max_step,
        })
    }
}

/// ω (rad/s) of the fastest undamped mode of M q̈ + (K_b + k v vᵀ) q = 0 with
/// k the largest Σk_i of a segment over its phases `bounds` (docs/model.md
/// §7: the LTI's natural frequencies at that stiffness,
/// [`SixDofModes::at_stiffness`]; they grow with k).
fn fastest_mode(system: &GearSystem, sums: &SegmentSums, bounds: [f64; 2]) -> f64 {
    let k_max = bounds
        .map(|tau| sums.k[1].mul_add(tau, sums.k[0]))
        .into_iter()
        .fold(0.0, f64::max);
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
    /// `d`, through σ^(TERMS−1): with θ(σ) = 2πN τ̄(σ) = θ0 + θ1 σ + θ2 σ²,
    /// (sin θ)' = θ' cos θ and (cos θ)' = −θ' sin θ give
    /// (k+1) S_{k+1} = θ1 C_k + 2θ2 C_{k−1} and (k+1) C_{k+1} = −θ1 S_k − 2θ2 S_{k−1}.
    fn series(&self, d: &StepDrive, h: f64) -> [f64; TERMS] {
        let w = 2.0 * PI * self.harmonic;
        let (t1, t2) = (w * d.mesh_rate * h, w * 0.5 * d.mesh_accel * h * h);
        let (mut sin, mut cos) = ([0.0; TERMS], [0.0; TERMS]);
        (sin[0], cos[0]) = (w * d.tau).sin_cos();
        for k in 0..TERMS - 1 {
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

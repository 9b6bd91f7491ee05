//! The benchmark peer (issue 16): a plain fixed-step RK4 of the 6DOF LTV model
//! (docs/model.md §6), written the way a competent engineer would in an
//! afternoon, to measure the simulator against. Not used by any model path.
//!
//! What it integrates: q = [y_p, x_p, θ_p, θ_g, x_g, y_g] and q̇ (12 states,
//! equations (6.4)–(6.9)), smooth flanks (e_i = 0), friction model I (or none),
//! the `simplified` stiffness (3.2) whose linear pieces are precomputed per
//! event segment (k_i = a + b τ̄, μ_i constant, X_pi linear in τ̄), mesh damping
//! c_i = (3.6) × k_i, physical bearing dampers (3.7). Steps: `steps_per_cycle`
//! per mesh cycle aligned with the stiffness events (§8.1), cut where the drive
//! changes; stage coefficients at each step's start, middle and end. States
//! only, no outputs, no allocation in the stepping loop.

use nalgebra::SVector;
use thiserror::Error;

use super::grid::{cycle_events, period_steps};
use super::system::GearSystem;
use crate::excitation::friction::FrictionModel;
use crate::excitation::stiffness::StiffnessSource;
use crate::gear::{rpm_to_rad_per_s, MAX_PAIRS};

/// The peer's state: q (m, rad) then q̇ (m/s, rad/s).
pub type PeerState = SVector<f64, 12>;

/// Why the peer cannot run a system.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("the RK4 peer runs only the 6dof-ltv model with simplified stiffness, coulomb or no friction, physical damping, no freeze, no contact loss, no tip relief and smooth flanks: {0}")]
pub struct PeerUnsupported(pub &'static str);

/// One drive piece: speed and torque linear from `start` to `end` (held when
/// equal), over `seconds`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerPiece {
    pub seconds: f64,
    /// Pinion speed at the piece's start and end, rpm.
    pub speed_start_rpm: f64,
    pub speed_end_rpm: f64,
    /// Pinion torque at the piece's start and end, N·m.
    pub torque_start_nm: f64,
    pub torque_end_nm: f64,
}

/// The linear pieces of one event segment of the cycle, per pair slot.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Segment {
    /// k_i(τ̄) = k0 + k1 τ̄ (0 out of contact), N/m.
    pub(super) k0: [f64; MAX_PAIRS],
    pub(super) k1: [f64; MAX_PAIRS],
    /// μ_i (signed).
    pub(super) mu: [f64; MAX_PAIRS],
    /// X_pi(τ̄) = x0 + p_b τ̄, m.
    pub(super) x0: [f64; MAX_PAIRS],
}

/// One step of the cycle grid: phases τ̄ and its segment.
#[derive(Debug, Clone, Copy)]
struct PeerStep {
    start: f64,
    end: f64,
    segment: usize,
}

/// Constant terms of the equations of motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Constants {
    pub(super) rbp: f64,
    pub(super) rbg: f64,
    /// 1/m_p, 1/m_g, 1/J_p, 1/J_g.
    pub(super) inv: [f64; 4],
    /// Bearing k and c for y_p, x_p, x_g, y_g.
    pub(super) k: [f64; 4],
    pub(super) c: [f64; 4],
    /// c_i / k_i, s.
    pub(super) damping_per_k: f64,
    /// X_pi + X_gi = T1T2, m.
    pub(super) line: f64,
    pub(super) base_pitch: f64,
    pub(super) slots: usize,
    pub(super) z_p: f64,
}

/// The peer for one gear system.
#[derive(Debug, Clone)]
pub struct Rk4Peer {
    c: Constants,
    segments: Vec<Segment>,
    steps: Vec<PeerStep>,
}

/// The model's coefficients as linear pieces between the cycle's events: what
/// the peer and the simulator's Taylor-series path ([`super::series`]) integrate.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct LinearSegments {
    pub(super) c: Constants,
    pub(super) segments: Vec<Segment>,
    /// The segments' bounds τ̄ in the cycle: segment j is [bounds[j], bounds[j + 1]].
    pub(super) bounds: Vec<f64>,
}

/// Stage coefficients: the summed mesh terms at one instant.
#[derive(Debug, Clone, Copy)]
struct Stage {
    k: [f64; MAX_PAIRS],
    mu: [f64; MAX_PAIRS],
    xp: [f64; MAX_PAIRS],
    torque: f64,
}

impl Rk4Peer {
    /// The peer of `system` with `steps_per_cycle` steps per mesh cycle besides events.
    pub fn new(system: &GearSystem, steps_per_cycle: usize) -> Result<Self, PeerUnsupported> {
        if !system.mesh.pinion_surface.is_smooth() {
            return Err(PeerUnsupported("undulation.pinion.kind"));
        }
        if !system.mesh.gear_surface.is_smooth() {
            return Err(PeerUnsupported("undulation.gear.kind"));
        }
        let LinearSegments {
            c,
            segments,
            bounds,
        } = LinearSegments::new(system)?;
        let events = &bounds[..bounds.len() - 1];
        let steps = period_steps(events, 1, steps_per_cycle)
            .iter()
            .map(|st| PeerStep {
                start: st.start,
                end: st.end,
                segment: bounds
                    .windows(2)
                    .position(|w| w[0] == st.seg_start)
                    .unwrap_or(0),
            })
            .collect();
        Ok(Rk4Peer { c, segments, steps })
    }
}

impl LinearSegments {
    /// The pieces of `system` (its stiffness, friction and damping; the
    /// excitation is not looked at), or why its model is not of this kind.
    pub(super) fn new(system: &GearSystem) -> Result<Self, PeerUnsupported> {
        use super::system::{LtiDamping, ModelKind};
        if system.model != ModelKind::SixDofLtv {
            return Err(PeerUnsupported("analysis.model"));
        }
        if !matches!(system.mesh.stiffness, StiffnessSource::Simplified(_)) {
            return Err(PeerUnsupported("mesh.stiffness.model"));
        }
        let mu0 = match system.mesh.friction {
            FrictionModel::Coulomb { mu0 } => mu0,
            FrictionModel::None => 0.0,
            _ => return Err(PeerUnsupported("friction.model")),
        };
        if system.ltv_modal_damping.is_some() || system.lti_damping != LtiDamping::Physical {
            return Err(PeerUnsupported("analysis.damping"));
        }
        let f = system.freeze;
        if f.stiffness || f.friction || f.moment_arm {
            return Err(PeerUnsupported("analysis.freeze"));
        }
        if system.excitation != super::system::Excitation::Undulation {
            return Err(PeerUnsupported("excitation"));
        }
        if system.contact_loss {
            return Err(PeerUnsupported("analysis.contact_loss"));
        }
        if system.mesh.tip_relief.amount > 0.0 {
            return Err(PeerUnsupported("gear.tip_relief.amount_um"));
        }
        let mesh = &system.mesh;
        let pair = &mesh.pair;
        let b = &system.bearings;
        let n = pair.max_slot();
        let c = Constants {
            rbp: pair.base_radius_p,
            rbg: pair.base_radius_g,
            inv: [
                1.0 / system.mass_p,
                1.0 / system.mass_g,
                1.0 / system.inertia_p,
                1.0 / system.inertia_g,
            ],
            k: [b.ky_p, b.kx_p, b.kx_g, b.ky_g],
            c: [b.cy_p, b.cx_p, b.cx_g, b.cy_g],
            damping_per_k: mesh.damping_per_stiffness(),
            line: pair.line_of_action,
            base_pitch: pair.base_pitch,
            slots: (n + 1).min(MAX_PAIRS),
            z_p: f64::from(pair.spec.pinion.teeth),
        };
        let events = cycle_events(mesh);
        let torque = 0.0; // the simplified stiffness does not depend on torque
        let mut segments = Vec::with_capacity(events.len());
        let mut bounds = events.clone();
        bounds.push(1.0);
        for w in bounds.windows(2) {
            let (a, e) = (w[0], w[1]);
            let (ta, te) = (a + 0.25 * (e - a), a + 0.75 * (e - a));
            let mut s = Segment::default();
            for i in 0..c.slots {
                let shift = (n - i) as f64;
                let in_contact = shift + 0.5 * (a + e) <= pair.contact_ratio;
                let k_of = |tau: f64| {
                    if in_contact {
                        mesh.stiffness.pair_stiffness(shift + tau, torque)
                    } else {
                        0.0
                    }
                };
                let (ka, ke) = (k_of(ta), k_of(te));
                s.k1[i] = (ke - ka) / (te - ta);
                s.k0[i] = ka - s.k1[i] * ta;
                s.x0[i] = pair.u_at(shift);
                let mid_u = pair.u_at(shift + 0.5 * (a + e));
                s.mu[i] = if in_contact {
                    mu0 * (mid_u - pair.u_pitch).signum()
                } else {
                    0.0
                };
            }
            segments.push(s);
        }
        Ok(LinearSegments {
            c,
            segments,
            bounds,
        })
    }
}

impl Rk4Peer {
    /// The mesh terms at cycle phase τ̄ of `segment`, torque T_p.
    #[inline(always)]
    fn stage(&self, segment: usize, tau: f64, torque: f64) -> Stage {
        let s = &self.segments[segment];
        let mut st = Stage {
            k: [0.0; MAX_PAIRS],
            mu: s.mu,
            xp: [0.0; MAX_PAIRS],
            torque,
        };
        for i in 0..self.c.slots {
            st.k[i] = s.k0[i] + s.k1[i] * tau;
            st.xp[i] = s.x0[i] + self.c.base_pitch * tau;
        }
        st
    }

    /// ẋ of the 6DOF equations (6.4)–(6.9) with the stage's coefficients.
    #[inline(always)]
    fn derivative(&self, st: &Stage, x: &PeerState) -> PeerState {
        let c = &self.c;
        let delta = x[1] + c.rbp * x[2] - c.rbg * x[3] - x[4];
        let rate = x[7] + c.rbp * x[8] - c.rbg * x[9] - x[10];
        let (mut sn, mut sf, mut sxp, mut sxg) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..c.slots {
            let n = st.k[i] * (delta + c.damping_per_k * rate);
            let f = st.mu[i] * n;
            sn += n;
            sf += f;
            sxp += st.xp[i] * f;
            sxg += (c.line - st.xp[i]) * f;
        }
        let mut d = PeerState::zeros();
        for j in 0..6 {
            d[j] = x[6 + j];
        }
        let tg = st.torque * c.rbg / c.rbp;
        d[6] = (-c.c[0] * x[6] - c.k[0] * x[0] - sf) * c.inv[0];
        d[7] = (-c.c[1] * x[7] - c.k[1] * x[1] - sn) * c.inv[0];
        d[8] = (st.torque - c.rbp * sn - sxp) * c.inv[2];
        d[9] = (-tg + c.rbg * sn + sxg) * c.inv[3];
        d[10] = (-c.c[2] * x[10] - c.k[2] * x[4] + sn) * c.inv[1];
        d[11] = (-c.c[3] * x[11] - c.k[3] * x[5] + sf) * c.inv[1];
        d
    }

    /// Integrate `pieces` one after the other from state `x` at mesh phase
    /// `phase` (cycles); returns the number of RK4 steps taken.
    pub fn run(&self, x: &mut PeerState, phase: &mut f64, pieces: &[PeerPiece]) -> u64 {
        let mut steps = 0;
        for p in pieces {
            steps += self.piece(x, phase, p);
        }
        steps
    }

    /// One drive piece.
    fn piece(&self, x: &mut PeerState, phase: &mut f64, p: &PeerPiece) -> u64 {
        if p.seconds <= 0.0 {
            return 0;
        }
        // Φ(s) = Φ0 + a s + ½ b s², f_m = a + b s, torque T0 + r s.
        let per = self.c.z_p / (2.0 * std::f64::consts::PI);
        let a = per * rpm_to_rad_per_s(p.speed_start_rpm);
        let b = per * (rpm_to_rad_per_s(p.speed_end_rpm) - rpm_to_rad_per_s(p.speed_start_rpm))
            / p.seconds;
        let rate = (p.torque_end_nm - p.torque_start_nm) / p.seconds;
        let phase0 = *phase;
        let at = |s: f64| phase0 + a * s + 0.5 * b * s * s;
        // Time at which the phase has advanced by d cycles.
        let time_of = |d: f64| {
            if b == 0.0 {
                d / a
            } else {
                2.0 * d / (a + (a * a + 2.0 * b * d).max(0.0).sqrt())
            }
        };
        let end_phase = at(p.seconds);
        let mut cycle = phase0.floor();
        let tau0 = phase0 - cycle;
        let mut j = self
            .steps
            .partition_point(|st| st.end <= tau0)
            .min(self.steps.len() - 1);
        let (mut s, mut from, mut count) = (0.0, phase0, 0);
        loop {
            let st = self.steps[j];
            let to_phase = cycle + st.end;
            let last = to_phase >= end_phase;
            let s1 = if last {
                p.seconds
            } else {
                time_of(to_phase - phase0).min(p.seconds)
            };
            let h = s1 - s;
            if h > 0.0 {
                let sm = s + 0.5 * h;
                let tau = |phase: f64| (phase - cycle).clamp(st.start, st.end);
                let t0 = p.torque_start_nm;
                let k0 = self.stage(st.segment, tau(from), t0 + rate * s);
                let km = self.stage(st.segment, tau(at(sm)), t0 + rate * sm);
                let k1 = self.stage(
                    st.segment,
                    tau(if last { end_phase } else { to_phase }),
                    t0 + rate * s1,
                );
                let d1 = self.derivative(&k0, x);
                let d2 = self.derivative(&km, &(*x + d1 * (0.5 * h)));
                let d3 = self.derivative(&km, &(*x + d2 * (0.5 * h)));
                let d4 = self.derivative(&k1, &(*x + d3 * h));
                *x += (d1 + (d2 + d3) * 2.0 + d4) * (h / 6.0);
                count += 1;
            }
            if last {
                break;
            }
            s = s1;
            from = to_phase;
            j += 1;
            if j == self.steps.len() {
                j = 0;
                cycle += 1.0;
            }
        }
        *phase = end_phase;
        count
    }
}

/// Pieces of a stamped, held drive history (time s, speed rpm, torque N·m),
/// sorted by time, up to `end` s: each sample holds until the next.
pub fn held_pieces(samples: &[(f64, f64, f64)], end: f64) -> Vec<PeerPiece> {
    let mut out = Vec::with_capacity(samples.len());
    for (i, &(t, rpm, torque)) in samples.iter().enumerate() {
        let next = samples.get(i + 1).map_or(end, |s| s.0.min(end));
        if next > t {
            out.push(PeerPiece {
                seconds: next - t,
                speed_start_rpm: rpm,
                speed_end_rpm: rpm,
                torque_start_nm: torque,
                torque_end_nm: torque,
            });
        }
    }
    out
}

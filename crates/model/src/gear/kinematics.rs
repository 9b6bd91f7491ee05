//! Mesh kinematics (docs/model.md §2): mesh phase, pair slots, engaged teeth.

use super::geometry::GearPair;

/// Largest number of pair slots handled (σ < 4).
pub const MAX_PAIRS: usize = 4;

/// One pair slot i at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSlot {
    /// Slot index i (0 = oldest pair, n = the pair that entered this cycle).
    pub index: usize,
    /// Contact position u_i along the line of action, m.
    pub u: f64,
    /// Normalised position ū_i = (u_i − u_A)/p_b.
    pub ubar: f64,
    /// Whether u_A ≤ u_i ≤ u_E.
    pub in_contact: bool,
    /// Engagement number e = k − (n − i) (pair e entered at mesh phase Φ = e).
    pub engagement: i64,
    /// Pinion tooth j = e mod z_p.
    pub pinion_tooth: u32,
    /// Gear tooth l = e mod z_g.
    pub gear_tooth: u32,
}

/// The mesh phase Φ split into the cycle count k = floor(Φ) and τ̄ = Φ − k ∈ [0, 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPosition {
    pub cycle: i64,
    pub fraction: f64,
}

impl MeshPosition {
    /// Split a mesh phase Φ (mesh cycles).
    pub fn from_phase(phase: f64) -> Self {
        let k = phase.floor();
        MeshPosition {
            cycle: k as i64,
            fraction: phase - k,
        }
    }
}

/// The pair slots i = 0..=n at mesh phase Φ (docs/model.md §2). Returns the slots and
/// their number (n + 1); slots out of contact are included with `in_contact = false`.
pub fn pair_slots(pair: &GearPair, phase: f64) -> ([PairSlot; MAX_PAIRS], usize) {
    let pos = MeshPosition::from_phase(phase);
    let n = pair.max_slot();
    let zp = i64::from(pair.spec.pinion.teeth);
    let zg = i64::from(pair.spec.gear.teeth);
    let mut slots = [PairSlot {
        index: 0,
        u: 0.0,
        ubar: 0.0,
        in_contact: false,
        engagement: 0,
        pinion_tooth: 0,
        gear_tooth: 0,
    }; MAX_PAIRS];
    let count = (n + 1).min(MAX_PAIRS);
    for (i, slot) in slots.iter_mut().enumerate().take(count) {
        let ubar = (n - i) as f64 + pos.fraction;
        let engagement = pos.cycle - (n - i) as i64;
        *slot = PairSlot {
            index: i,
            u: pair.u_at(ubar),
            ubar,
            in_contact: ubar <= pair.contact_ratio,
            engagement,
            pinion_tooth: engagement.rem_euclid(zp) as u32,
            gear_tooth: engagement.rem_euclid(zg) as u32,
        };
    }
    (slots, count)
}

/// Mesh phase Φ(t) = ∫ z_p Ω_p(t)/(2π) dt, advanced step by step.
///
/// Within a step the pinion speed is taken as linear in time between its values
/// at the two ends, for which the trapezoidal increment is exact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshPhase {
    /// Φ, mesh cycles.
    pub phase: f64,
}

impl MeshPhase {
    /// Advance by `dt` (s) with pinion speed going linearly from `omega_start` to
    /// `omega_end` (rad/s), for a pinion with `pinion_teeth` teeth.
    pub fn advance(&mut self, pinion_teeth: u32, omega_start: f64, omega_end: f64, dt: f64) {
        self.phase += f64::from(pinion_teeth) * 0.5 * (omega_start + omega_end) * dt
            / (2.0 * std::f64::consts::PI);
    }
}

/// Pinion speed in rad/s from rpm.
pub fn rpm_to_rad_per_s(rpm: f64) -> f64 {
    rpm * 2.0 * std::f64::consts::PI / 60.0
}

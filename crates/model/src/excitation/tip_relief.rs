//! Linear tip relief, the same on both gears (docs/model.md §4).

use crate::config::typed::TipReliefParams;
use crate::gear::GearPair;

/// Material removed linearly in roll angle from `start_roll_angle` to the tip,
/// reaching `amount` there. Positive = the pair separates (like Δh_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipRelief {
    /// Roll angle where relief starts, rad.
    pub start_roll_angle: f64,
    /// Relief at the tip, m.
    pub amount: f64,
}

impl TipRelief {
    /// No relief.
    pub fn none() -> Self {
        TipRelief {
            start_roll_angle: 0.0,
            amount: 0.0,
        }
    }

    /// From the `gear.tip_relief.*` parameters.
    pub fn from_params(t: &TipReliefParams) -> Self {
        TipRelief {
            start_roll_angle: t.start_roll_angle_deg.to_radians(),
            amount: t.amount_um * 1e-6,
        }
    }

    /// Relief (m) and its slope d/d(roll) (m/rad) at a roll angle, for a tip at `tip_roll`.
    fn ramp(&self, roll: f64, tip_roll: f64) -> (f64, f64) {
        if tip_roll <= self.start_roll_angle || roll <= self.start_roll_angle {
            return (0.0, 0.0);
        }
        if roll >= tip_roll {
            return (self.amount, 0.0);
        }
        let slope = self.amount / (tip_roll - self.start_roll_angle);
        (slope * (roll - self.start_roll_angle), slope)
    }

    /// Combined relief of pinion and gear tips for a contact at u, m.
    #[inline]
    pub fn separation(&self, pair: &GearPair, u: f64) -> f64 {
        self.separation_and_slope(pair, u).0
    }

    /// Combined relief (m) and its derivative along the path d/du (m/m).
    #[inline]
    pub fn separation_and_slope(&self, pair: &GearPair, u: f64) -> (f64, f64) {
        if self.amount == 0.0 {
            return (0.0, 0.0);
        }
        let tip_p = pair.pinion_roll_angle(pair.u_end);
        let tip_g = pair.gear_roll_angle(pair.u_start);
        let (p, dp) = self.ramp(pair.pinion_roll_angle(u), tip_p);
        let (g, dg) = self.ramp(pair.gear_roll_angle(u), tip_g);
        // Pinion roll = u/r_bp, gear roll = (T1T2 − u)/r_bg.
        (p + g, dp / pair.base_radius_p - dg / pair.base_radius_g)
    }
}

//! The thesis's simplified periodic stiffness variation (docs/model.md §3, source 1).

use crate::config::typed::StiffnessParams;
use crate::error::{Error, Result};
use crate::gear::GearPair;

/// Piecewise-linear pair stiffness through the eight points of docs/model.md §3.
/// The mesh stiffness Σk_i is then a trapezoidal wave between k_L and k_H = r k_L
/// whose mesh-cycle mean is exactly k̄.
#[derive(Debug, Clone, PartialEq)]
pub struct SimplifiedStiffness {
    /// Knots ū (mesh cycles) of the piecewise-linear k_pair.
    knots: [f64; 8],
    /// Stiffness at the knots, N/m.
    values: [f64; 8],
    /// k_L, single-pair-zone mesh stiffness, N/m.
    pub k_low: f64,
    /// k_H = r k_L, double-pair-zone mesh stiffness, N/m.
    pub k_high: f64,
}

impl SimplifiedStiffness {
    /// Build from mean stiffness k̄ (N/m), ratio r = k_H/k_L, ramp width w (mesh
    /// cycles) and contact ratio σ. Requires 1 < σ < 2 and 0 < w < (σ − 1)/2.
    pub fn new(mean: f64, ratio: f64, ramp_width: f64, contact_ratio: f64) -> Result<Self> {
        let sigma = contact_ratio;
        if !(sigma > 1.0 && sigma < 2.0) {
            return Err(Error::invalid(
                "mesh.stiffness.model",
                "simplified",
                format!("only for contact ratios in (1, 2); this pair has σ = {sigma:.4} (use table or analytical)"),
            ));
        }
        let w = ramp_width;
        let w_max = (sigma - 1.0) / 2.0;
        if !(w > 0.0 && w < w_max) {
            return Err(Error::invalid(
                "mesh.stiffness.ramp_width",
                w,
                format!("a number in (0, {w_max:.4}) for σ = {sigma:.4}"),
            ));
        }
        // Mean of the trapezoidal wave: k_H(σ−1−w) + k_L(2−σ+w) = k̄.
        let k_low = mean / (ratio * (sigma - 1.0 - w) + 2.0 - sigma + w);
        let k_high = ratio * k_low;
        let half = k_high / 2.0;
        Ok(SimplifiedStiffness {
            knots: [
                0.0,
                w,
                sigma - 1.0 - w,
                sigma - 1.0,
                1.0,
                1.0 + w,
                sigma - w,
                sigma,
            ],
            values: [0.0, half, half, k_low, k_low, half, half, 0.0],
            k_low,
            k_high,
        })
    }

    /// Build from the `mesh.stiffness.*` parameters.
    pub fn from_params(s: &StiffnessParams, pair: &GearPair) -> Result<Self> {
        Self::new(
            s.mean_mn_per_m * 1e6,
            s.double_to_single_ratio,
            s.ramp_width,
            pair.contact_ratio,
        )
    }

    /// k_pair(ū), N/m; zero outside [0, σ].
    #[inline]
    pub fn pair_stiffness(&self, ubar: f64) -> f64 {
        self.segment(ubar).map_or(0.0, |j| {
            let x = &self.knots;
            let t = (ubar - x[j]) / (x[j + 1] - x[j]);
            self.values[j] + t * (self.values[j + 1] - self.values[j])
        })
    }

    /// Index j of the knot interval [x_j, x_{j+1}] holding ū (None outside [0, σ]).
    #[inline]
    fn segment(&self, ubar: f64) -> Option<usize> {
        let x = &self.knots;
        if !(ubar >= x[0] && ubar <= x[7]) {
            return None;
        }
        let mut j = 0;
        while j < 6 && ubar > x[j + 1] {
            j += 1;
        }
        Some(j)
    }

    /// dk_pair/dū, N/m per mesh cycle, on the segment that holds ū (the one
    /// [`Self::pair_stiffness`] interpolates on); zero outside [0, σ].
    #[inline]
    pub fn pair_stiffness_slope(&self, ubar: f64) -> f64 {
        self.segment(ubar).map_or(0.0, |j| {
            (self.values[j + 1] - self.values[j]) / (self.knots[j + 1] - self.knots[j])
        })
    }

    /// The knots, where k_pair has kinks.
    pub fn breakpoints(&self) -> &[f64; 8] {
        &self.knots
    }
}

//! Tooth surface undulation h(ζ) of each gear (docs/model.md §4).
//!
//! Every tooth j of a gear carries a profile deviation h_j(ζ) (m, positive =
//! material added) along the profile coordinate ζ (involute arc from the base
//! circle, or roll distance u − u_A). Kinds: `smooth`, `sinusoidal`,
//! `periodic`, `random_phase`, `random_height` (all h_j = H_j sin(κζ + φ_j)) and
//! `measured` (interpolated per-tooth traces). [`ToothSurface::deviation`] is in
//! the hot path: it does not allocate, is O(1) for the sine kinds and a binary
//! search for traces.

mod params;
pub mod rng;
pub mod traces;

pub use rng::PhaseDistribution;
pub use traces::ToothTraces;

use crate::gear::GearPair;

/// Which gear of the pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GearSide {
    Pinion,
    Gear,
}

impl GearSide {
    /// The parameter-name segment: `pinion` or `gear`.
    pub fn name(self) -> &'static str {
        match self {
            GearSide::Pinion => "pinion",
            GearSide::Gear => "gear",
        }
    }

    /// Number of teeth of this gear in `pair`.
    pub fn teeth(self, pair: &GearPair) -> u32 {
        match self {
            GearSide::Pinion => pair.spec.pinion.teeth,
            GearSide::Gear => pair.spec.gear.teeth,
        }
    }
}

/// The profile coordinate ζ along which an undulation is laid out (docs/model.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coordinate {
    /// Involute arc length from the base circle: s_p = u²/(2r_bp), s_g = (T1T2 − u)²/(2r_bg).
    Arc,
    /// Roll distance along the line of action from the start of contact: u − u_A
    /// (on both gears, so dζ/du = 1).
    Roll,
}

impl From<crate::config::choice::Coordinate> for Coordinate {
    /// From `undulation.<side>.coordinate`.
    fn from(c: crate::config::choice::Coordinate) -> Self {
        use crate::config::choice::Coordinate as Word;
        match c {
            Word::Arc => Coordinate::Arc,
            Word::Roll => Coordinate::Roll,
        }
    }
}

/// The shape of every tooth's deviation.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// h = 0.
    Smooth,
    /// h_j(ζ) = H_j sin(κ ζ + φ_j), per-tooth heights H_j (m) and phases φ_j (rad),
    /// κ in rad/m.
    Sine {
        wavenumber: f64,
        heights: Vec<f64>,
        phases: Vec<f64>,
    },
    /// Interpolated per-tooth traces.
    Traces(ToothTraces),
}

/// The surface deviations of all teeth of one gear.
#[derive(Debug, Clone, PartialEq)]
pub struct ToothSurface {
    side: GearSide,
    coordinate: Coordinate,
    shape: Shape,
    /// True when every tooth carries the same deviation (Δh is then mesh-periodic).
    uniform: bool,
}

impl ToothSurface {
    /// A smooth surface (H = 0).
    pub fn smooth(side: GearSide) -> Self {
        ToothSurface {
            side,
            coordinate: Coordinate::Arc,
            shape: Shape::Smooth,
            uniform: true,
        }
    }

    /// The same sine on every tooth: h(ζ) = H sin(κ ζ + φ); H in m, κ in rad/m.
    pub fn uniform_sine(
        side: GearSide,
        teeth: u32,
        coordinate: Coordinate,
        amplitude: f64,
        wavenumber: f64,
        phase: f64,
    ) -> Self {
        let n = teeth as usize;
        ToothSurface {
            side,
            coordinate,
            shape: Shape::Sine {
                wavenumber,
                heights: vec![amplitude; n],
                phases: vec![phase; n],
            },
            uniform: true,
        }
    }

    /// A sine per tooth: h_j(ζ) = H_j sin(κ ζ + φ_j), H_j in m (`heights`), φ_j in
    /// rad (`phases`), κ in rad/m; tooth j = index. Uniform when every tooth has
    /// the same (H_j, φ_j), or every H_j is zero.
    ///
    /// # Panics
    /// If `heights` and `phases` differ in length or are empty.
    pub fn per_tooth_sine(
        side: GearSide,
        coordinate: Coordinate,
        wavenumber: f64,
        heights: Vec<f64>,
        phases: Vec<f64>,
    ) -> Self {
        assert!(
            !heights.is_empty() && heights.len() == phases.len(),
            "one height and one phase per tooth"
        );
        let same = heights
            .iter()
            .zip(&phases)
            .all(|t| t == (&heights[0], &phases[0]));
        let flat = heights.iter().all(|&h| h == 0.0);
        ToothSurface {
            side,
            coordinate,
            shape: Shape::Sine {
                wavenumber,
                heights,
                phases,
            },
            uniform: same || flat,
        }
    }

    /// Measured traces along `coordinate`, one per tooth (tooth j = trace j).
    /// Uniform when every tooth's trace is the same.
    pub fn measured(side: GearSide, coordinate: Coordinate, traces: ToothTraces) -> Self {
        ToothSurface {
            side,
            coordinate,
            uniform: traces.is_uniform(),
            shape: Shape::Traces(traces),
        }
    }

    /// Whether the surface is smooth (H = 0: no excitation Δh).
    pub fn is_smooth(&self) -> bool {
        matches!(self.shape, Shape::Smooth)
    }

    /// Which gear this surface belongs to.
    pub fn side(&self) -> GearSide {
        self.side
    }

    /// The profile coordinate ζ of the deviations.
    pub fn coordinate(&self) -> Coordinate {
        self.coordinate
    }

    /// True when every tooth carries the same deviation.
    pub fn is_uniform(&self) -> bool {
        self.uniform
    }

    /// Wavenumber κ (rad/m) of the sine kinds; `None` for smooth and measured.
    pub fn wavenumber(&self) -> Option<f64> {
        match &self.shape {
            Shape::Sine { wavenumber, .. } => Some(*wavenumber),
            _ => None,
        }
    }

    /// Per-tooth heights H_j (m) of the sine kinds; `None` for smooth and measured.
    pub fn heights(&self) -> Option<&[f64]> {
        match &self.shape {
            Shape::Sine { heights, .. } => Some(heights),
            _ => None,
        }
    }

    /// Per-tooth phases φ_j (rad) of the sine kinds; `None` for smooth and measured.
    pub fn phases(&self) -> Option<&[f64]> {
        match &self.shape {
            Shape::Sine { phases, .. } => Some(phases),
            _ => None,
        }
    }

    /// The measured traces, if this surface is of kind `measured`.
    pub fn traces(&self) -> Option<&ToothTraces> {
        match &self.shape {
            Shape::Traces(t) => Some(t),
            _ => None,
        }
    }

    /// ζ(u) and dζ/du of a contact at u on this gear, m and m/m.
    #[inline]
    fn coordinate_at(&self, pair: &GearPair, u: f64) -> (f64, f64) {
        match (self.coordinate, self.side) {
            (Coordinate::Roll, _) => (u - pair.u_start, 1.0),
            (Coordinate::Arc, GearSide::Pinion) => (pair.arc_pinion(u), u / pair.base_radius_p),
            (Coordinate::Arc, GearSide::Gear) => (
                pair.arc_gear(u),
                -(pair.line_of_action - u) / pair.base_radius_g,
            ),
        }
    }

    /// Deviation h (m, positive = material added) of `tooth` at contact u (m),
    /// and its derivative dh/du (m/m) (docs/model.md §4). No allocation; O(1) for the
    /// sine kinds, a binary search for measured traces.
    ///
    /// # Panics
    /// If `tooth` is not below the number of teeth of this gear.
    #[inline]
    pub fn deviation(&self, pair: &GearPair, tooth: u32, u: f64) -> (f64, f64) {
        match &self.shape {
            Shape::Smooth => (0.0, 0.0),
            Shape::Sine {
                wavenumber,
                heights,
                phases,
            } => {
                let j = tooth as usize;
                let (zeta, dzeta) = self.coordinate_at(pair, u);
                let (s, c) = (wavenumber * zeta + phases[j]).sin_cos();
                (heights[j] * s, heights[j] * c * wavenumber * dzeta)
            }
            Shape::Traces(traces) => {
                let (zeta, dzeta) = self.coordinate_at(pair, u);
                let (h, slope) = traces.eval(tooth as usize, zeta);
                (h, slope * dzeta)
            }
        }
    }
}

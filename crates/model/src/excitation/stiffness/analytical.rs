//! Analytical pair stiffness by the potential-energy method (docs/model.md §3, source 3).
//!
//! k_pair(ū) is computed from the geometry and material of [`GearPair`] alone:
//!
//! ```text
//! 1/k_pair = 1/k_h + Σ_{p,g} (1/k_b + 1/k_s + 1/k_a + 1/k_f)
//! ```
//!
//! with, per tooth, the bending, shear and axial-compression compliances of the
//! tooth as a cantilever of varying section (Yang & Lin 1987; Tian 2004), the
//! fillet-foundation (gear body) compliance of Sainsot, Velex & Duverger (ASME
//! J. Mech. Des. 126, 2004), and the constant Hertzian stiffness of Yang & Lin,
//! k_h = π E b / (4 (1 − ν²)). All quantities are SI (m, N, Pa); the table is
//! load-independent (its only curve has `torque_nm = 0`): load dependence comes
//! from the load-sharing solve of docs/model.md §4 with tip relief.
//!
//! # Tooth geometry (interpretation)
//!
//! Each tooth is described in its own frame: origin at the gear centre, y along
//! the tooth centreline (outwards), x across it; h(y) = x is the half thickness.
//!
//! - Tooth thickness: zero profile shift and zero backlash, i.e. the circular
//!   thickness at the standard pitch circle is π m / 2. The half angle of the
//!   tooth at the base circle is then ψ_b = π/(2z) + inv α (α the standard
//!   pressure angle, inv α = tan α − α).
//! - Involute flank, parametrised by the roll parameter t = tan α_r
//!   (α_r the profile pressure angle at radius r = r_b √(1 + t²)) and
//!   τ = t − ψ_b: x = r_b (t cos τ − sin τ), y = r_b (t sin τ + cos τ),
//!   dy/dt = r_b t cos τ. This is the usual "half thickness from the involute
//!   function": x = r sin(ψ_b − inv α_r).
//! - Contact: a contact at u on the line of action lies at the pinion roll
//!   parameter t = u / r_bp and at the gear roll parameter t = (T1T2 − u)/r_bg
//!   (docs/model.md §1). The load acts along the line of action, i.e. normal to the
//!   flank; the load angle α_1 between the force and the x axis (the normal to
//!   the centreline) is α_1 = τ_c = t_c − ψ_b (negative near the base circle).
//!   The force line crosses the centreline at y_i = y_c − x_c tan α_1, so the
//!   bending moment at section y is F cos α_1 (y_i − y) (Yang & Lin's
//!   (d − x) cos α_1 − h sin α_1 term).
//! - Below the base circle (root circle r_f < r_b, as for the reference gear):
//!   the flank continues as a straight radial line from the base circle down to
//!   the root circle, x = r sin ψ_b, y = r cos ψ_b for r ∈ [r_f, r_b] (the
//!   simplification of Chen & Shao / Ma et al.; the real trochoidal fillet is
//!   thicker, see "Limits" below). If r_f ≥ r_b the involute itself reaches
//!   the root circle and is used down to r_f.
//! - The cantilever starts on the root circle (at y_0 = r_f cos ψ_b for the
//!   radial section, r_f cos ψ(r_f) on the involute otherwise).
//! - Root thickness of the Sainsot term: S_f = 2 r_f θ_f, θ_f the tooth half
//!   angle where the fillet meets the root circle. Sainsot et al. fitted
//!   their formula to generated teeth, so by default θ_f is that of a tooth
//!   cut by a rack of tip radius ρ_fP = 0.38 m to the dedendum r − r_f (zero
//!   profile shift): θ_f = [π/2 + 2 h_f* tan α + 2 ρ* (1 − sin α)/cos α] / z,
//!   at most π/z (full-round root). The reference gear's deep dedendum
//!   (1.44 m) leaves no room for a flat at the root: its root is full round
//!   and S_f = 2π r_f / z = 8.95 mm. With
//!   [`AnalyticalOptions::rack_tip_radius_coefficient`] = `None`, θ_f is the
//!   half angle of the radially extrapolated flank instead (θ_f = ψ_b when
//!   r_f < r_b; 5.66 mm for the reference gear).
//! - u_f is measured from the root chord y_f = r_f cos θ_f (the base of the
//!   tooth of thickness S_f) to the point y_i where the force line crosses
//!   the centreline.
//!
//! # Compliances (per tooth, force F along the line of action)
//!
//! With A(y) = 2 h b, I(y) = (2h)³ b / 12 and G = E / (2 (1 + ν)):
//!
//! ```text
//! 1/k_b = ∫ cos²α_1 (y_i − y)² / (E I) dy
//! 1/k_s = ∫ 1.2 cos²α_1 / (G A) dy
//! 1/k_a = ∫ sin²α_1 / (E A) dy         (y from the foot y_0 to the contact y_c)
//! 1/k_f = cos²α_1 / (E b) [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan²α_1)]
//! ```
//!
//! For the fillet foundation (Sainsot et al.): α_m = α_1; u_f = y_i − y_f is
//! the distance from the root chord to the point where the force line crosses
//! the centreline; S_f = 2 r_f θ_f the tooth thickness at the root circle;
//! X*(h_fi, θ_f) = A/θ_f² + B h_fi² + C h_fi/θ_f + D/θ_f + E h_fi + F with
//! h_fi = r_f / r_int (r_int: bore radius of the gear body, see
//! [`AnalyticalOptions::bore_radius_ratio`]) and the published coefficients
//! (see `SAINSOT`).
//!
//! The integrals are evaluated by Gauss–Legendre quadrature in t (involute
//! part) and in r (radial part below the base circle); the integrands are
//! smooth, so a few tens of nodes give ~1e-10 relative accuracy. The section
//! below the base circle does not depend on the contact, so its moments
//! ∫ sⁿ / I dy (n = 0, 1, 2, s = y − y_0) and ∫ 1/A dy are precomputed once
//! per gear.
//!
//! # Limits and figures
//!
//! The radial section below the base circle is thinner than a generated
//! fillet, so the beam terms err on the compliant side; the bore radius is not
//! part of the gear parameters and is an option here (h_fi = 2 by default).
//! Plane stress (E, not E/(1 − ν²)) is used in the beam terms, as in Yang &
//! Lin and Tian, appropriate for narrow faces such as the reference gear's
//! (b = 2 m). For the reference gear the defaults give a peak pair stiffness
//! of 78.2 MN/m at the pitch point and a mean mesh stiffness of 110 MN/m,
//! inside the ISO 6336-1 bands of docs/model.md §3 (72–80 and 103–115 MN/m); the
//! radially extrapolated S_f gives 62.6 MN/m. The bore radius matters through
//! the body term: r_int/r_f = 0.3 / 0.4 / 0.6 / 0.7 give a peak of 64.9 /
//! 73.3 / 81.4 / 83.6 MN/m (mean 93 / 104 / 114 / 117 MN/m). The body (foundation) term is
//! the largest compliance at the pitch point (both teeth: 6.6e-9 m/N), then
//! shear (3.5e-9), bending (1.7e-9) and Hertz (0.9e-9).

use super::table::{StiffnessCurve, StiffnessTable};
use crate::error::{Error, Result};
use crate::gear::GearPair;

/// Options of the analytical stiffness computation.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticalOptions {
    /// Number of contact positions tabulated over [0, σ] (equally spaced,
    /// both ends included); at least 2.
    pub positions: usize,
    /// Bore (inner) radius of each gear body as a fraction of its root radius,
    /// r_int / r_f ∈ (0, 1); enters the Sainsot fillet-foundation term as
    /// h_fi = r_f / r_int. Default 0.5 (h_fi = 2, a solid hub on a shaft of
    /// half the root diameter; the bore is not among the gear parameters).
    pub bore_radius_ratio: f64,
    /// Gauss–Legendre nodes per integration segment (default 24; 8..=64).
    pub quadrature_nodes: usize,
    /// Tip radius ρ_fP of the generating rack as a multiple of the module,
    /// which fixes the root thickness S_f = 2 r_f θ_f of the Sainsot term
    /// (clamped at the full-round radius the dedendum allows). Default
    /// `Some(0.38)` (the ISO 53 basic rack). `None`: S_f of the flank
    /// extrapolated straight (radially) down to the root circle, θ_f = ψ_b,
    /// like the beam section below the base circle (more compliant).
    pub rack_tip_radius_coefficient: Option<f64>,
}

impl Default for AnalyticalOptions {
    fn default() -> Self {
        AnalyticalOptions {
            positions: 201,
            bore_radius_ratio: 0.5,
            quadrature_nodes: 24,
            rack_tip_radius_coefficient: Some(0.38),
        }
    }
}

/// Sainsot, Velex & Duverger (2004) coefficients [A, B, C, D, E, F] of the
/// polynomials L*, M*, P*, Q* (rows, in that order).
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Shear correction factor of the Yang–Lin shear term.
const SHEAR_FACTOR: f64 = 1.2;

/// Compliances of one tooth at one contact, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ToothCompliance {
    /// Bending, 1/k_b.
    pub bending: f64,
    /// Shear, 1/k_s.
    pub shear: f64,
    /// Axial compression, 1/k_a.
    pub axial: f64,
    /// Fillet foundation, 1/k_f.
    pub foundation: f64,
}

impl ToothCompliance {
    /// 1/k_b + 1/k_s + 1/k_a + 1/k_f, m/N.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n).
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { x } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = nf * (x * pn - pm) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    (nodes, weights)
}

/// Quadrature rule mapped onto [a, b] on demand.
struct Quadrature {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl Quadrature {
    fn new(n: usize) -> Self {
        let (nodes, weights) = gauss_legendre(n);
        Quadrature { nodes, weights }
    }

    /// ∫_a^b f, f returning several integrands at once.
    fn integrate<const K: usize>(&self, a: f64, b: f64, f: impl Fn(f64) -> [f64; K]) -> [f64; K] {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let mut acc = [0.0; K];
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            let v = f(mid + half * x);
            for (s, vi) in acc.iter_mut().zip(v) {
                *s += w * half * vi;
            }
        }
        acc
    }
}

/// One gear's tooth, precomputed for cheap evaluation at any contact.
#[derive(Debug, Clone, PartialEq)]
struct ToothModel {
    /// Base radius r_b, m.
    base_radius: f64,
    /// Half angle of the tooth at the base circle ψ_b, rad.
    base_half_angle: f64,
    /// Lowest roll parameter of the involute part of the cantilever.
    t_low: f64,
    /// Roll parameter at the tip circle.
    t_tip: f64,
    /// Foot of the cantilever on the root circle, y_0 (= r_f cos ψ_b for the
    /// radial section, r_f cos ψ(r_f) on the involute), m.
    y_beam: f64,
    /// Level of the root chord of the Sainsot term, y_f = r_f cos θ_f, m.
    y_chord: f64,
    /// Section below the base circle: ∫ sⁿ/I' dy (n = 0, 1, 2) and ∫ 1/A' dy,
    /// with I' = I/b = (2/3) h³, A' = A/b = 2h, s = y − y_0 (zeros if r_f ≥ r_b).
    root_moments: [f64; 4],
    /// Sainsot L*, M*, P*, Q*.
    fillet: [f64; 4],
    /// Tooth thickness at the root circle S_f, m.
    root_thickness: f64,
    /// E b (Pa·m = N/m).
    eb: f64,
    /// G b, N/m.
    gb: f64,
}

/// Half angle θ_f of the tooth at the root circle of a gear generated by a
/// rack of tip radius ρ = `rho_coef`·m cutting to the dedendum h_f = r − r_f
/// (zero profile shift): the flat of the rack tip, of half width
/// c = π m/4 − h_f tan α − ρ (1 − sin α)/cos α, generates the root circle, so
/// the half space there spans c / r and θ_f = π/z − c/r; a negative c (a
/// dedendum too deep for ρ) means a full-round root, θ_f = π/z.
fn generated_root_half_angle(
    z: f64,
    module: f64,
    alpha: f64,
    root_radius: f64,
    rho_coef: f64,
) -> f64 {
    let r = module * z / 2.0;
    let h_f = r - root_radius;
    let c = std::f64::consts::PI * module / 4.0
        - h_f * alpha.tan()
        - rho_coef * module * (1.0 - alpha.sin()) / alpha.cos();
    std::f64::consts::PI / z - c.max(0.0) / r
}

impl ToothModel {
    /// Build the tooth of the pinion or gear (`name`) of `pair`, with `teeth`
    /// teeth and base, root and tip radii in m.
    #[allow(clippy::too_many_arguments)]
    fn new(
        name: &str,
        teeth: u32,
        base_radius: f64,
        root_radius: f64,
        tip_radius: f64,
        pair: &GearPair,
        options: &AnalyticalOptions,
        quad: &Quadrature,
    ) -> Result<Self> {
        let spec = &pair.spec;
        let alpha = spec.pressure_angle;
        let z = f64::from(teeth);
        let psi_b = std::f64::consts::PI / (2.0 * z) + (alpha.tan() - alpha);
        let rb = base_radius;
        let rf = root_radius;
        let t_tip = ((tip_radius / rb).powi(2) - 1.0).sqrt();
        // Half thickness at the tip: the tooth must not be pointed.
        let tip_half = rb * (t_tip * (t_tip - psi_b).cos() - (t_tip - psi_b).sin());
        if tip_half.is_nan() || tip_half <= 0.0 {
            return Err(Error::invalid(
                format!("gear.{name}.outside_diameter_mm"),
                format!("{:.4}", 2e3 * tip_radius),
                "a tip circle below the pointed-tooth diameter (the analytical stiffness \
                 needs a tip land)",
            ));
        }
        // The cantilever: radial section below the base circle, then the involute.
        let (t_low, flank_half_angle, y_beam, root_moments) = if rf < rb {
            let (s, c) = psi_b.sin_cos();
            let y0 = rf * c;
            // r ∈ [r_f, r_b]: h = r sin ψ_b, y = r cos ψ_b, dy = cos ψ_b dr.
            let m = quad.integrate(rf, rb, |r| {
                let h = r * s;
                let sy = r * c - y0;
                let inv_i = 1.0 / (2.0 / 3.0 * h * h * h);
                [
                    inv_i * c,
                    sy * inv_i * c,
                    sy * sy * inv_i * c,
                    c / (2.0 * h),
                ]
            });
            (0.0, psi_b, y0, m)
        } else {
            let t0 = ((rf / rb).powi(2) - 1.0).sqrt();
            let psi_f = psi_b - (t0 - t0.atan());
            (t0, psi_f, rf * psi_f.cos(), [0.0; 4])
        };
        if flank_half_angle.is_nan() || flank_half_angle <= 0.0 {
            return Err(Error::invalid(
                format!("gear.{name}.root_diameter_mm"),
                format!("{:.4}", 2e3 * rf),
                "a root circle where the tooth still has a positive thickness",
            ));
        }
        let theta_f = match options.rack_tip_radius_coefficient {
            Some(rho) => generated_root_half_angle(z, spec.module, alpha, rf, rho),
            None => flank_half_angle,
        };
        let h_fi = 1.0 / options.bore_radius_ratio;
        let fillet = SAINSOT.map(|[a, b, c, d, e, f]| {
            a / (theta_f * theta_f)
                + b * h_fi * h_fi
                + c * h_fi / theta_f
                + d / theta_f
                + e * h_fi
                + f
        });
        let e = spec.youngs_modulus;
        let g = e / (2.0 * (1.0 + spec.poisson_ratio));
        Ok(ToothModel {
            base_radius: rb,
            base_half_angle: psi_b,
            t_low,
            t_tip,
            y_beam,
            y_chord: rf * theta_f.cos(),
            root_moments,
            fillet,
            root_thickness: 2.0 * rf * theta_f,
            eb: e * spec.face_width,
            gb: g * spec.face_width,
        })
    }

    /// Compliances at the contact with roll parameter t_c (= tan of the profile
    /// pressure angle at the contact), m/N.
    fn compliance(&self, t_c: f64, quad: &Quadrature) -> ToothCompliance {
        let rb = self.base_radius;
        let psi = self.base_half_angle;
        let tau_c = t_c - psi;
        let (sin_c, cos_c) = tau_c.sin_cos();
        let x_c = rb * (t_c * cos_c - sin_c);
        let y_c = rb * (t_c * sin_c + cos_c);
        let y_i = y_c - x_c * sin_c / cos_c;
        let arm0 = y_i - self.y_beam;
        let [m0, m1, m2, a_root] = self.root_moments;
        let root_bend = arm0 * arm0 * m0 - 2.0 * arm0 * m1 + m2;
        let [inv_bend, inv_area] = if t_c > self.t_low {
            quad.integrate(self.t_low, t_c, |t| {
                let (s, c) = (t - psi).sin_cos();
                let h = rb * (t * c - s);
                let y = rb * (t * s + c);
                let dy = rb * t * c;
                let arm = y_i - y;
                [arm * arm * dy / (2.0 / 3.0 * h * h * h), dy / (2.0 * h)]
            })
        } else {
            [0.0, 0.0]
        };
        let cos2 = cos_c * cos_c;
        let ratio = (y_i - self.y_chord) / self.root_thickness;
        let [l, m, p, q] = self.fillet;
        let tan2 = (sin_c / cos_c).powi(2);
        ToothCompliance {
            bending: cos2 * (root_bend + inv_bend) / self.eb,
            shear: SHEAR_FACTOR * cos2 * (a_root + inv_area) / self.gb,
            axial: sin_c * sin_c * (a_root + inv_area) / self.eb,
            foundation: cos2 / self.eb * (l * ratio * ratio + m * ratio + p * (1.0 + q * tan2)),
        }
    }
}

/// The pair model: both teeth and the Hertzian term, ready for evaluation.
struct PairModel<'a> {
    pair: &'a GearPair,
    pinion: ToothModel,
    gear: ToothModel,
    quad: Quadrature,
    /// Yang–Lin Hertzian compliance 4 (1 − ν²) / (π E b), m/N.
    hertz: f64,
}

/// Compliances of the pair at one contact, m/N.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairCompliance {
    pub pinion: ToothCompliance,
    pub gear: ToothCompliance,
    pub hertz: f64,
}

impl PairCompliance {
    /// k_pair = 1 / (1/k_h + Σ tooth compliances), N/m.
    pub fn stiffness(&self) -> f64 {
        1.0 / (self.hertz + self.pinion.total() + self.gear.total())
    }
}

impl<'a> PairModel<'a> {
    fn new(pair: &'a GearPair, options: &AnalyticalOptions) -> Result<Self> {
        check_options(options)?;
        let quad = Quadrature::new(options.quadrature_nodes);
        let s = &pair.spec;
        let pinion = ToothModel::new(
            "pinion",
            s.pinion.teeth,
            pair.base_radius_p,
            s.pinion.root_radius,
            s.pinion.outside_radius,
            pair,
            options,
            &quad,
        )?;
        let gear = ToothModel::new(
            "gear",
            s.gear.teeth,
            pair.base_radius_g,
            s.gear.root_radius,
            s.gear.outside_radius,
            pair,
            options,
            &quad,
        )?;
        let hertz = 4.0 * (1.0 - s.poisson_ratio.powi(2))
            / (std::f64::consts::PI * s.youngs_modulus * s.face_width);
        Ok(PairModel {
            pair,
            pinion,
            gear,
            quad,
            hertz,
        })
    }

    /// Compliances at normalised position ū ∈ [0, σ].
    fn compliance(&self, ubar: f64) -> PairCompliance {
        let u = self.pair.u_at(ubar);
        let t_p = (u / self.pair.base_radius_p).min(self.pinion.t_tip);
        let t_g = ((self.pair.line_of_action - u) / self.pair.base_radius_g).min(self.gear.t_tip);
        PairCompliance {
            pinion: self.pinion.compliance(t_p, &self.quad),
            gear: self.gear.compliance(t_g, &self.quad),
            hertz: self.hertz,
        }
    }
}

fn check_options(o: &AnalyticalOptions) -> Result<()> {
    if o.positions < 2 {
        return Err(Error::invalid(
            "analytical.positions",
            o.positions,
            "at least 2 positions",
        ));
    }
    if !(o.bore_radius_ratio > 0.0 && o.bore_radius_ratio < 1.0) {
        return Err(Error::invalid(
            "analytical.bore_radius_ratio",
            o.bore_radius_ratio,
            "a bore radius between 0 and the root radius (ratio in (0, 1))",
        ));
    }
    if let Some(rho) = o.rack_tip_radius_coefficient {
        if rho.is_nan() || rho < 0.0 {
            return Err(Error::invalid(
                "analytical.rack_tip_radius_coefficient",
                rho,
                "a rack tip radius ≥ 0 (multiple of the module)",
            ));
        }
    }
    if !(8..=64).contains(&o.quadrature_nodes) {
        return Err(Error::invalid(
            "analytical.quadrature_nodes",
            o.quadrature_nodes,
            "8 to 64 Gauss–Legendre nodes",
        ));
    }
    Ok(())
}

/// Tabulate k_pair(ū) of `pair` by the potential-energy method (docs/model.md §3,
/// source 3): `options.positions` equally spaced positions ū ∈ [0, σ], N/m.
/// The table is load-independent (one curve at 0 N·m).
pub fn analytical_table(pair: &GearPair, options: &AnalyticalOptions) -> Result<StiffnessTable> {
    let model = PairModel::new(pair, options)?;
    let n = options.positions;
    let sigma = pair.contact_ratio;
    let ubar: Vec<f64> = (0..n).map(|j| sigma * j as f64 / (n - 1) as f64).collect();
    let stiffness = ubar
        .iter()
        .map(|&x| model.compliance(x).stiffness())
        .collect();
    StiffnessTable::new(
        vec![StiffnessCurve {
            torque_nm: 0.0,
            ubar,
            stiffness,
        }],
        sigma,
        "analytical",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ParamSet;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let q = Quadrature::new(8);
        // ∫_0^2 x^15 dx = 2^16/16.
        let [v] = q.integrate(0.0, 2.0, |x| [x.powi(15)]);
        assert!((v - 4096.0).abs() < 1e-9, "{v}");
    }

    #[test]
    fn reference_pair_breakdown() {
        let pair = GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).unwrap();
        let model = PairModel::new(&pair, &AnalyticalOptions::default()).unwrap();
        let sigma = pair.contact_ratio;
        // Yang–Lin Hertz constant.
        let s = &pair.spec;
        let kh = std::f64::consts::PI * s.youngs_modulus * s.face_width
            / (4.0 * (1.0 - s.poisson_ratio.powi(2)));
        assert!((model.hertz * kh - 1.0).abs() < 1e-12);
        // Full-round root of the deep-dedendum reference gear: S_f = 2π r_f / z.
        let sf = 2.0 * std::f64::consts::PI * s.pinion.root_radius / 28.0;
        assert!((model.pinion.root_thickness / sf - 1.0).abs() < 1e-12);
        for j in 0..=20 {
            let x = sigma * j as f64 / 20.0;
            let c = model.compliance(x);
            for t in [c.pinion, c.gear] {
                assert!(t.bending > 0.0 && t.shear > 0.0 && t.axial >= 0.0 && t.foundation > 0.0);
            }
            // Identical gears, symmetric path: k(ū) = k(σ − ū), teeth swapped.
            let m = model.compliance(sigma - x);
            assert!((c.stiffness() / m.stiffness() - 1.0).abs() < 1e-9);
            assert!((c.pinion.bending / m.gear.bending - 1.0).abs() < 1e-9);
        }
        // The bending compliance of a tooth grows as the contact climbs to its tip.
        let low = model.compliance(0.0);
        let high = model.compliance(sigma);
        assert!(high.pinion.bending > 10.0 * low.pinion.bending);
    }

    #[test]
    fn generated_root_half_angle_limits() {
        let (z, m, a) = (28.0, 3.175e-3, 20f64.to_radians());
        let r = m * z / 2.0;
        // Standard 1.25 m dedendum with ρ = 0.38 m: a flat remains, θ_f < π/z.
        let t = generated_root_half_angle(z, m, a, r - 1.25 * m, 0.38);
        assert!(t < std::f64::consts::PI / z && t > 0.08, "{t}");
        // Deeper dedendum: full round.
        let t = generated_root_half_angle(z, m, a, r - 1.5 * m, 0.38);
        assert_eq!(t, std::f64::consts::PI / z);
    }
}

//! External spur gear pair geometry (docs/model.md §1). SI units throughout.

use super::kinematics::MAX_PAIRS;
use crate::config::typed::{BlankParams, GearParams};
use crate::config::ParamSet;
use crate::error::{Error, Result};

/// Shape of one gear of the pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearBlank {
    /// Number of teeth z.
    pub teeth: u32,
    /// Outside (tip) radius R_a, m.
    pub outside_radius: f64,
    /// Root radius r_f, m.
    pub root_radius: f64,
}

/// Inputs of the pair geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSpec {
    pub pinion: GearBlank,
    pub gear: GearBlank,
    /// Module m, m.
    pub module: f64,
    /// Standard pressure angle α, rad.
    pub pressure_angle: f64,
    /// Operating centre distance a, m.
    pub center_distance: f64,
    /// Face width b, m.
    pub face_width: f64,
    /// Young's modulus E, Pa (both gears).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (both gears).
    pub poisson_ratio: f64,
}

impl PairSpec {
    /// The reference "NASA Glenn" pair of docs/model.md §1.
    pub fn nasa_glenn() -> Self {
        Self::from_params(&ParamSet::nasa_glenn().typed().gear)
    }

    /// Read the `gear.*` parameters (already range-checked individually).
    pub fn from_params(g: &GearParams) -> Self {
        let blank = |b: &BlankParams| GearBlank {
            teeth: b.teeth,
            outside_radius: b.outside_diameter_mm * 0.5e-3,
            root_radius: b.root_diameter_mm * 0.5e-3,
        };
        PairSpec {
            pinion: blank(&g.pinion),
            gear: blank(&g.gear),
            module: g.module_mm * 1e-3,
            pressure_angle: g.pressure_angle_deg.to_radians(),
            center_distance: g.center_distance_mm * 1e-3,
            face_width: g.face_width_mm * 1e-3,
            youngs_modulus: g.youngs_modulus_gpa * 1e9,
            poisson_ratio: g.poisson_ratio,
        }
    }
}

/// Derived geometry of a gear pair. Contact-path coordinate u is measured
/// from T1 (the pinion's base tangent point) along the line of action.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearPair {
    pub spec: PairSpec,
    /// Pitch radii r = m z / 2, m.
    pub pitch_radius_p: f64,
    pub pitch_radius_g: f64,
    /// Base radii r_b = r cos α, m.
    pub base_radius_p: f64,
    pub base_radius_g: f64,
    /// Operating pressure angle α_w, rad.
    pub operating_pressure_angle: f64,
    /// Length of the line of action T1T2 = a sin α_w, m.
    pub line_of_action: f64,
    /// Start of contact u_A, m.
    pub u_start: f64,
    /// End of contact u_E, m.
    pub u_end: f64,
    /// Pitch point u_P, m.
    pub u_pitch: f64,
    /// Base pitch p_b = 2π r_bp / z_p, m.
    pub base_pitch: f64,
    /// Contact ratio σ = (u_E − u_A)/p_b.
    pub contact_ratio: f64,
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

impl GearPair {
    /// Derive the geometry and reject pairs that cannot mesh (docs/model.md §1).
    pub fn new(spec: PairSpec) -> Result<Self> {
        let zp = f64::from(spec.pinion.teeth);
        let zg = f64::from(spec.gear.teeth);
        let rp = spec.module * zp / 2.0;
        let rg = spec.module * zg / 2.0;
        let rbp = rp * spec.pressure_angle.cos();
        let rbg = rg * spec.pressure_angle.cos();
        let mm = |x: f64| format!("{:.4}", x * 1e3);
        let a = spec.center_distance;
        if a <= rbp + rbg {
            return Err(Error::invalid(
                "gear.center_distance_mm",
                mm(a),
                format!("greater than the sum of base radii {} mm", mm(rbp + rbg)),
            ));
        }
        for (name, blank, r) in [("pinion", &spec.pinion, rp), ("gear", &spec.gear, rg)] {
            if blank.outside_radius <= r {
                return Err(Error::invalid(
                    format!("gear.{name}.outside_diameter_mm"),
                    mm(2.0 * blank.outside_radius),
                    format!("greater than the pitch diameter {} mm", mm(2.0 * r)),
                ));
            }
        }
        let alpha_w = ((rbp + rbg) / a).acos();
        let t1t2 = a * alpha_w.sin();
        let u_start = t1t2 - (spec.gear.outside_radius.powi(2) - rbg * rbg).sqrt();
        let u_end = (spec.pinion.outside_radius.powi(2) - rbp * rbp).sqrt();
        let u_pitch = rbp * alpha_w.tan();
        let base_pitch = 2.0 * std::f64::consts::PI * rbp / zp;
        if u_start <= 0.0 {
            return Err(Error::invalid(
                "gear.gear.outside_diameter_mm",
                mm(2.0 * spec.gear.outside_radius),
                format!(
                    "small enough that contact starts beyond the pinion base tangent point \
                     (interference: u_A = {} mm)",
                    mm(u_start)
                ),
            ));
        }
        if u_end >= t1t2 {
            return Err(Error::invalid(
                "gear.pinion.outside_diameter_mm",
                mm(2.0 * spec.pinion.outside_radius),
                format!(
                    "small enough that contact ends before the gear base tangent point \
                     (interference: u_E = {} mm ≥ T1T2 = {} mm)",
                    mm(u_end),
                    mm(t1t2)
                ),
            ));
        }
        // The active profile must start above the root circle on both gears.
        let sap_p = (rbp * rbp + u_start * u_start).sqrt();
        let sap_g = (rbg * rbg + (t1t2 - u_end).powi(2)).sqrt();
        for (name, blank, sap) in [("pinion", &spec.pinion, sap_p), ("gear", &spec.gear, sap_g)] {
            if blank.root_radius >= sap {
                return Err(Error::invalid(
                    format!("gear.{name}.root_diameter_mm"),
                    mm(2.0 * blank.root_radius),
                    format!(
                        "less than the start-of-active-profile diameter {} mm",
                        mm(2.0 * sap)
                    ),
                ));
            }
        }
        let contact_ratio = (u_end - u_start) / base_pitch;
        if contact_ratio < 1.0 {
            return Err(Error::invalid(
                "gear.pinion.outside_diameter_mm",
                mm(2.0 * spec.pinion.outside_radius),
                format!("tip diameters giving a contact ratio ≥ 1 (σ = {contact_ratio:.4})"),
            ));
        }
        // The pair slots of docs/model.md §2 are held in fixed arrays of MAX_PAIRS.
        if contact_ratio >= MAX_PAIRS as f64 {
            return Err(Error::invalid(
                "gear.pinion.outside_diameter_mm",
                mm(2.0 * spec.pinion.outside_radius),
                format!(
                    "tip diameters giving a contact ratio < {MAX_PAIRS} (σ = {contact_ratio:.4})"
                ),
            ));
        }
        Ok(GearPair {
            spec,
            pitch_radius_p: rp,
            pitch_radius_g: rg,
            base_radius_p: rbp,
            base_radius_g: rbg,
            operating_pressure_angle: alpha_w,
            line_of_action: t1t2,
            u_start,
            u_end,
            u_pitch,
            base_pitch,
            contact_ratio,
        })
    }

    /// The pair described by the `gear.*` parameters.
    pub fn from_params(g: &GearParams) -> Result<Self> {
        Self::new(PairSpec::from_params(g))
    }

    /// n = floor(σ): the pair slots are i = 0..=n.
    pub fn max_slot(&self) -> usize {
        self.contact_ratio.floor() as usize
    }

    /// Normalised contact position ū = (u − u_A)/p_b ∈ [0, σ].
    pub fn ubar(&self, u: f64) -> f64 {
        (u - self.u_start) / self.base_pitch
    }

    /// Contact position u (m) at normalised position ū.
    pub fn u_at(&self, ubar: f64) -> f64 {
        self.u_start + ubar * self.base_pitch
    }

    /// ū of the pitch point.
    pub fn ubar_pitch(&self) -> f64 {
        self.ubar(self.u_pitch)
    }

    /// Moment arms (X_p, X_g) = (u, T1T2 − u) of a contact at u, m.
    pub fn moment_arms(&self, u: f64) -> (f64, f64) {
        (u, self.line_of_action - u)
    }

    /// Involute arc coordinate from the base circle, pinion: s_p = u²/(2 r_bp), m.
    pub fn arc_pinion(&self, u: f64) -> f64 {
        u * u / (2.0 * self.base_radius_p)
    }

    /// Involute arc coordinate from the base circle, gear: s_g = (T1T2 − u)²/(2 r_bg), m.
    pub fn arc_gear(&self, u: f64) -> f64 {
        let v = self.line_of_action - u;
        v * v / (2.0 * self.base_radius_g)
    }

    /// Pinion diameter through the contact at u, m.
    pub fn pinion_diameter_at(&self, u: f64) -> f64 {
        2.0 * (self.base_radius_p.powi(2) + u * u).sqrt()
    }

    /// Pinion roll angle at contact u: u / r_bp, rad.
    pub fn pinion_roll_angle(&self, u: f64) -> f64 {
        u / self.base_radius_p
    }

    /// Gear roll angle at contact u: (T1T2 − u) / r_bg, rad.
    pub fn gear_roll_angle(&self, u: f64) -> f64 {
        (self.line_of_action - u) / self.base_radius_g
    }

    /// Start of active profile (SAP) diameter of the pinion, m.
    pub fn sap_diameter(&self) -> f64 {
        self.pinion_diameter_at(self.u_start)
    }

    /// Lowest point of single tooth contact on the pinion, diameter, m.
    pub fn lpstc_diameter(&self) -> f64 {
        self.pinion_diameter_at(self.u_end - self.base_pitch)
    }

    /// Highest point of single tooth contact on the pinion, diameter, m.
    pub fn hpstc_diameter(&self) -> f64 {
        self.pinion_diameter_at(self.u_start + self.base_pitch)
    }

    /// Length of approach u_P − u_A, m.
    pub fn approach_length(&self) -> f64 {
        self.u_pitch - self.u_start
    }

    /// Length of recess u_E − u_P, m.
    pub fn recess_length(&self) -> f64 {
        self.u_end - self.u_pitch
    }

    /// Gear speed Ω_g = Ω_p z_p / z_g for pinion speed Ω_p (rad/s).
    pub fn gear_speed(&self, omega_p: f64) -> f64 {
        omega_p * f64::from(self.spec.pinion.teeth) / f64::from(self.spec.gear.teeth)
    }

    /// Mesh frequency dΦ/dt = z_p Ω_p / 2π (Hz) at pinion speed Ω_p (rad/s).
    pub fn mesh_rate(&self, omega_p: f64) -> f64 {
        f64::from(self.spec.pinion.teeth) * omega_p / (2.0 * std::f64::consts::PI)
    }

    /// Mesh frequency f_m = z_p · rpm / 60, Hz.
    pub fn mesh_frequency_hz(&self, speed_rpm: f64) -> f64 {
        f64::from(self.spec.pinion.teeth) * speed_rpm / 60.0
    }

    /// Hunting period in mesh cycles: lcm(z_p, z_g).
    pub fn hunting_cycles(&self) -> u64 {
        let (a, b) = (
            u64::from(self.spec.pinion.teeth),
            u64::from(self.spec.gear.teeth),
        );
        a / gcd(a, b) * b
    }

    /// Velocities of a contact at u for pinion speed Ω_p (rad/s), m/s.
    pub fn contact_velocities(&self, u: f64, omega_p: f64) -> ContactVelocities {
        let omega_g = self.gear_speed(omega_p);
        let rolling_p = omega_p * u;
        let rolling_g = omega_g * (self.line_of_action - u);
        let sliding = rolling_p - rolling_g;
        let entraining = 0.5 * (rolling_p + rolling_g);
        ContactVelocities {
            sliding,
            rolling_p,
            rolling_g,
            entraining,
            slide_to_roll: if entraining != 0.0 {
                sliding / entraining
            } else {
                0.0
            },
        }
    }

    /// Effective modulus E* = [(1−ν²)/E + (1−ν²)/E]⁻¹, Pa.
    pub fn effective_modulus(&self) -> f64 {
        let s = &self.spec;
        s.youngs_modulus / (2.0 * (1.0 - s.poisson_ratio.powi(2)))
    }
}

/// Sliding, rolling and entraining velocities of one contact (docs/model.md §1), m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactVelocities {
    /// v_s = Ω_p u − Ω_g (T1T2 − u), zero at the pitch point.
    pub sliding: f64,
    /// v_p = Ω_p u.
    pub rolling_p: f64,
    /// v_g = Ω_g (T1T2 − u).
    pub rolling_g: f64,
    /// v_e = (v_p + v_g)/2.
    pub entraining: f64,
    /// SR = v_s / v_e.
    pub slide_to_roll: f64,
}

//! The words a choice parameter accepts, as enums: the registry's accepted
//! lists are these enums' `WORDS`, so the two cannot drift apart.

/// An enum of parameter words: each variant deserialises from, and prints as, its word.
macro_rules! choice {
    ($(#[$meta:meta])* $name:ident { $($(#[$vmeta:meta])* $variant:ident = $word:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize)]
        pub enum $name {
            $($(#[$vmeta])* #[serde(rename = $word)] $variant),+
        }

        impl $name {
            /// Every accepted word, in documentation order.
            pub const WORDS: &'static [&'static str] = &[$($word),+];

            /// The parameter word of this choice.
            pub fn word(self) -> &'static str {
                match self {
                    $(Self::$variant => $word),+
                }
            }
        }
    };
}

choice!(
    /// `undulation.<side>.kind` (docs/model.md §4).
    UndulationKind {
        Smooth = "smooth",
        Sinusoidal = "sinusoidal",
        Periodic = "periodic",
        RandomPhase = "random_phase",
        RandomHeight = "random_height",
        Measured = "measured",
    }
);

choice!(
    /// `undulation.<side>.coordinate`: the profile coordinate ζ (docs/model.md §4).
    Coordinate {
        /// Involute arc length from the base circle.
        Arc = "arc",
        /// Roll distance along the line of action from the start of contact.
        Roll = "roll",
    }
);

choice!(
    /// `undulation.<side>.phase_distribution` of `random_phase` (docs/model.md §4).
    PhaseDistribution {
        Uniform = "uniform",
        Exponential = "exponential",
        ChiSquare = "chi_square",
        Poisson = "poisson",
        Rayleigh = "rayleigh",
    }
);

choice!(
    /// `mesh.stiffness.model`: the source of the pair stiffness (docs/model.md §3).
    StiffnessModel {
        Simplified = "simplified",
        Table = "table",
        Analytical = "analytical",
    }
);

choice!(
    /// `friction.model` (docs/model.md §5, models I–IV, or none).
    FrictionModel {
        None = "none",
        Coulomb = "coulomb",
        BenedictKelley = "benedict_kelley",
        XuEhl = "xu_ehl",
        SmoothedCoulomb = "smoothed_coulomb",
    }
);

choice!(
    /// What drives the dynamic model (`excitation`).
    Excitation {
        /// Per-pair net undulation Δh_i(t) (default).
        Undulation = "undulation",
        /// The loaded static transmission error ε(t) (thesis "ε(t) excitation").
        Ste = "ste",
    }
);

choice!(
    /// Which dynamic model (`analysis.model`, docs/model.md §6–§7).
    ModelKind {
        SixDofLtv = "6dof-ltv",
        OneDofLtv = "1dof-ltv",
        SixDofLti = "6dof-lti",
        OneDofLti = "1dof-lti",
    }
);

impl ModelKind {
    /// The parameter word, e.g. `6dof-ltv`.
    pub fn name(self) -> &'static str {
        self.word()
    }

    /// True for the six-degree-of-freedom models.
    pub fn is_six_dof(self) -> bool {
        matches!(self, ModelKind::SixDofLtv | ModelKind::SixDofLti)
    }

    /// True for the time-invariant models.
    pub fn is_lti(self) -> bool {
        matches!(self, ModelKind::SixDofLti | ModelKind::OneDofLti)
    }
}

choice!(
    /// One entry of `analysis.freeze`: a time-varying mesh parameter held at its mean.
    FreezeTarget {
        Stiffness = "stiffness",
        Friction = "friction",
        MomentArm = "moment_arm",
    }
);

choice!(
    /// `analysis.damping`.
    Damping {
        /// Bearing and mesh dampers.
        Physical = "physical",
        /// Constant C from the mean-stiffness modes (thesis eq. 29).
        Modal = "modal",
    }
);

choice!(
    /// `analysis.integrator`: how the transient model advances.
    Integrator {
        /// Taylor-series steps where the coefficients are linear between
        /// events (simplified stiffness, Coulomb or no friction, smooth or
        /// mesh-harmonic sinusoidal flanks, physical damping); RK4 elsewhere.
        Taylor = "taylor",
        /// The RK4 paths only (exact one-cycle propagator at held speed).
        Rk4 = "rk4",
    }
);

choice!(
    /// `node.interpolation`: speed/torque between stamped input samples.
    Interpolation {
        Hold = "hold",
        Linear = "linear",
    }
);

choice!(
    /// `record.compression`: chunk compression of recordings.
    Compression {
        Zstd = "zstd",
        None = "none",
    }
);

choice!(
    /// `compare.measured_type`: message types a measured stream may have.
    MeasuredType {
        Imu = "sensor_msgs/msg/Imu",
        AccelStamped = "geometry_msgs/msg/AccelStamped",
        Float64MultiArray = "std_msgs/msg/Float64MultiArray",
        VibrationBlock = "gearnoise_msgs/msg/VibrationBlock",
    }
);

choice!(
    /// `compare.unit`: unit of the measured values.
    AccelUnit {
        /// m/s².
        MetresPerSecondSquared = "m/s2",
        /// Standard gravity, 9.80665 m/s².
        G = "g",
    }
);

choice!(
    /// `compare.predicted_field`: the predicted acceleration compared with the measured stream.
    PredictedField {
        AccelPx = "accel_px",
        AccelPy = "accel_py",
        AccelGx = "accel_gx",
        AccelGy = "accel_gy",
    }
);

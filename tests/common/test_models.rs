//! Shared test models (issue 15 item 7, "the diffsol habit"): a few analytic and
//! reference cases, each with its parameter set and its known answer, that every
//! solver path runs (`tests/test_models.rs`): the exact one-cycle propagator
//! (shooting and transient, and the transient `Simulator` on it), RK4 step by
//! step on the event grid (shooting, transient, `Simulator::advance_rk4`, the
//! benchmark peer), and the LTI frequency response and modes.
//!
//! Each tolerance states where it comes from, with the figure measured when the
//! case was written next to it (here, or in `tests/test_models.rs` where the
//! tolerance depends on the path).

use gearnoise::acoustics::spectrum::single_sided_spectrum;
use gearnoise::config::ParamSet;
use gearnoise::dynamics::equations::{XI, X_G, X_P};
use gearnoise::dynamics::lti::Complex;
use gearnoise::dynamics::peer::{PeerPiece, PeerState, Rk4Peer};
use gearnoise::dynamics::periodic::periodic_steady_state_rk4;
use gearnoise::dynamics::propagator::CycleTable;
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::{
    periodic_steady_state, Channel, GearSystem, Method, OperatingPoint, SolverSettings, State,
    ALL_CHANNELS, CHANNELS,
};

/// A parameter set with its known answer.
#[derive(Debug, Clone, Copy)]
pub struct TestModel<A> {
    pub name: &'static str,
    /// `--set`-style overrides of `ParamSet::nasa_glenn()`.
    pub sets: &'static [&'static str],
    pub answer: A,
    /// Where the known answer comes from.
    pub source: &'static str,
}

/// A time-invariant mesh without excitation: the response is the static
/// one, DTE = W/k̄ with W = T_p/r_bp, bearing forces ∓W along X and 0
/// along Y, mean accelerations 0, and every harmonic 0.
#[derive(Debug, Clone, Copy)]
pub struct Static {
    /// Relative tolerance of the means.
    pub mean: f64,
    /// Largest harmonic, relative to the mean DTE (or W for forces), of
    /// the paths that take the DFT of uniform samples (exact for a constant).
    pub harmonics: f64,
    /// The same for the periodic solvers, whose Fourier sums use Simpson's
    /// rule on the event grid's unequal steps: a constant y leaks
    /// ~(2πnh)⁴/180 · y into harmonic n (1.3e-6 for n = 5, h = 1/256).
    pub simpson: f64,
}

/// A single-harmonic undulation on the LTI: Δh = −H sin(2πNΦ + φ), the
/// complex amplitude iH e^{iφ} at harmonic N; each output's harmonic N is the
/// frequency response at N ω_m, the other harmonics are 0.
#[derive(Debug, Clone, Copy)]
pub struct FrequencyResponse {
    pub harmonic: usize,
    /// H, m.
    pub amplitude_m: f64,
    /// φ, rad: Δh = −H sin(2πNΦ + φ) has the amplitude iH e^{iφ}.
    pub phase_rad: f64,
    /// Relative (complex) difference from the frequency response.
    pub tolerance: f64,
    /// The other harmonics, relative to harmonic N.
    pub others: f64,
}

/// The documented reference point: DTE (µm) and L_px (dB) at mesh
/// harmonics 1–5, and the paths' agreement with each other.
#[derive(Debug, Clone, Copy)]
pub struct Reference {
    pub dte_um: [f64; 5],
    /// Half the last printed digit, µm.
    pub dte_tolerance_um: f64,
    pub lpx_db: [f64; 5],
    /// Half the last printed digit, dB.
    pub lpx_tolerance_db: f64,
}

/// Natural frequencies, Hz: the 6DOF modes (0 the rigid-body mode) and the
/// 1DOF torsional mode.
#[derive(Debug, Clone, Copy)]
pub struct Modes {
    pub six_dof_hz: [f64; 6],
    pub one_dof_hz: f64,
    /// Half the last printed digit, Hz.
    pub tolerance_hz: f64,
    /// Relative distance of a lightly damped response peak from its mode.
    pub peak: f64,
}

impl<A> TestModel<A> {
    /// The reference preset with this case's overrides.
    pub fn params(&self) -> ParamSet {
        let mut p = ParamSet::nasa_glenn();
        for s in self.sets {
            p.apply_set(s)
                .unwrap_or_else(|e| panic!("{}: {s}: {e}", self.name));
        }
        p
    }

    pub fn system(&self) -> GearSystem {
        GearSystem::from_params(&self.params().typed()).unwrap()
    }
}

/// Static limit: the simplified stiffness with k_H = k_L (r = 1) keeps
/// Σk_i = k̄ at every phase (the pairs hand the load over linearly on the
/// ramps), and without friction or undulation nothing else varies, so the 6DOF
/// LTV is time-invariant in everything the elastic coordinates see. Every path
/// supports it, the RK4 peer included.
pub const STATIC_LIMIT: TestModel<Static> = TestModel {
    name: "static limit",
    sets: &[
        "mesh.stiffness.double_to_single_ratio=1",
        "friction.model=none",
    ],
    answer: Static {
        // Rounding (and the transient's 1e-10 stopping rule) only: the steady
        // state of a constant system is its equilibrium, which RK4 keeps.
        // Measured: means within 4.8e-13 (transient), 6e-14 (others);
        // harmonics 1.4e-13 (DFT paths), 3.9e-8 (Simpson paths).
        mean: 1e-11,
        harmonics: 1e-12,
        simpson: 1e-7,
    },
    source: "docs/model.md (3.3) with r = 1 (k_L = k_H = k̄), (4.7) without \
             undulation (ε = W/Σk_i), (6.5)/(6.8) at rest (bearings carry ∓W)",
};

/// Harmonic N of the single-harmonic undulation case.
pub const SINE_HARMONIC: usize = 3;

/// A single-harmonic undulation (`sinusoidal`, N = 3, H = 1 µm, φ = 0.5 rad)
/// on the 6DOF LTI with Coulomb friction (the LTI's +μ0): time integration
/// against (7.4).
pub const LTI_SINE: TestModel<FrequencyResponse> = TestModel {
    name: "LTI single harmonic",
    sets: &[
        "analysis.model=6dof-lti",
        "undulation.pinion.kind=sinusoidal",
        "undulation.pinion.harmonic=3",
        "undulation.pinion.amplitude_um=1",
        "undulation.pinion.phase_rad=0.5",
    ],
    answer: FrequencyResponse {
        harmonic: SINE_HARMONIC,
        amplitude_m: 1e-6,
        phase_rad: 0.5,
        // RK4 at 256 steps per cycle (ω h = 0.074 at the forcing, 6.8 kHz):
        // errors O((ωh)⁴) ≈ 1e-6; the convergence test checks the order.
        // Measured: 8.7e-7 (harmonics), 4.3e-7 (period-start state).
        tolerance: 3e-6,
        // A time-invariant model responds at the forcing harmonic only: the
        // DFT paths show rounding and residual transient. Measured: 5.0e-8.
        // (The periodic solvers' Simpson leak of the mean is allowed
        // separately in tests/test_models.rs.)
        others: 2e-7,
    },
    source: "docs/model.md §4.2 (sinusoidal: every slot sees H sin(2πNτ̄)), \
             (4.2) Δh = −h_p, (7.4) the frequency response",
};

/// The reference gear at 4875 rpm, 22.6 N·m, smooth flanks (the defaults).
pub const REFERENCE: TestModel<Reference> = TestModel {
    name: "reference point",
    sets: &[],
    answer: Reference {
        dte_um: [2.95, 2.52, 0.36, 0.12, 0.05],
        dte_tolerance_um: 0.005,
        lpx_db: [113.22, 123.56, 113.73, 109.32, 105.63],
        lpx_tolerance_db: 0.005,
    },
    source: "docs/validation.md (Dynamic transmission error, 6DOF; Sound pressure \
             along the line of action, assumed Γ), docs/model.md §10",
};

/// Natural frequencies, with light damping (ζ_m = ζ_b = 0.005) and no
/// friction, so that response peaks sit on the undamped modes to O(ζ²).
pub const MODES: TestModel<Modes> = TestModel {
    name: "natural frequencies",
    sets: &[
        "mesh.damping_ratio=0.005",
        "bearings.damping_ratio=0.005",
        "friction.model=none",
    ],
    answer: Modes {
        six_dof_hz: [0.0, 629.82, 739.04, 954.10, 1215.51, 5094.25],
        one_dof_hz: 3910.87,
        tolerance_hz: 0.005,
        // Accelerance peak of an isolated mode at ζ = 0.005: ω_n/sqrt(1 − 2ζ²)
        // = (1 + 2.5e-5) ω_n; the neighbouring modes' tails move it further.
        // Measured: 2.5e-5 (1DOF), 4.5e-5, 8.4e-5, 1.4e-4, 1.9e-4 (6DOF).
        peak: 5e-4,
    },
    source: "docs/model.md §7 (Reference system: 0, 629.82, 739.04, 954.10, \
             1215.51, 5094.25 Hz; 3910.87 Hz), docs/validation.md (thesis 630, \
             739, 954, 1215, 5097 Hz; 3900 Hz)",
};

// The solver paths every case runs through.

/// Mesh harmonics 1–5 are checked (and the mean, harmonic 0).
pub const HARMONICS: usize = 5;
/// Mesh cycles a transient from rest runs before it is sampled: the slowest
/// elastic mode (630 Hz at ζ ≈ 0.05) decays by e^-35 over them.
pub const SETTLE_CYCLES: usize = 400;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Path {
    TableShooting,
    TableTransient,
    Rk4Shooting,
    Rk4Transient,
    Simulator,
    SimulatorRk4,
    Peer,
}

pub const PATHS: [Path; 7] = [
    Path::TableShooting,
    Path::TableTransient,
    Path::Rk4Shooting,
    Path::Rk4Transient,
    Path::Simulator,
    Path::SimulatorRk4,
    Path::Peer,
];

/// The channels the peer computes (from its states alone).
pub const PEER_CHANNELS: [Channel; 5] = [
    Channel::Dte,
    Channel::BearingPx,
    Channel::BearingPy,
    Channel::BearingGx,
    Channel::BearingGy,
];

/// Mesh harmonics 0..=HARMONICS of each channel a path computes: complex
/// single-sided amplitudes, phase referred to Φ = 0 (docs/model.md (8.1)).
pub struct Spectrum {
    pub path: Path,
    pub coeffs: Vec<[Complex<f64>; CHANNELS]>,
    pub channels: Vec<Channel>,
    /// The elastic state at the start of the period (Φ ≡ 0).
    pub start: State,
}

impl Spectrum {
    pub fn at(&self, n: usize, ch: Channel) -> Complex<f64> {
        self.coeffs[n][ch as usize]
    }
}

pub fn operating_point<A>(model: &TestModel<A>) -> OperatingPoint {
    let p = model.params();
    OperatingPoint {
        speed_rpm: p.f64("operating.speed_rpm"),
        torque_nm: p.f64("operating.torque_nm"),
    }
}

/// The steady state of `system` at `op` by `path` on a grid of `steps` steps
/// per mesh cycle; None where the path does not model the system.
pub fn run(path: Path, system: &GearSystem, op: OperatingPoint, steps: usize) -> Option<Spectrum> {
    let settings = SolverSettings::new(steps, HARMONICS, 1);
    let periodic = |table: bool, method: Method| {
        let solve = if table {
            periodic_steady_state
        } else {
            periodic_steady_state_rk4
        };
        let sol = solve(system, op, 1, &settings, method).unwrap();
        (sol.spectrum.coeffs, sol.initial_state)
    };
    let table = CycleTable::supports(system);
    let (coeffs, start) = match path {
        Path::TableShooting if table => periodic(true, Method::Shooting),
        Path::TableTransient if table => periodic(true, Method::Transient),
        Path::Rk4Shooting => periodic(false, Method::Shooting),
        Path::Rk4Transient => periodic(false, Method::Transient),
        Path::Simulator if table => simulate(system, op, steps, false),
        Path::SimulatorRk4 => simulate(system, op, steps, true),
        Path::Peer => peer(system, op, steps)?,
        _ => return None,
    };
    let channels = if path == Path::Peer {
        PEER_CHANNELS.to_vec()
    } else {
        ALL_CHANNELS.to_vec()
    };
    Some(Spectrum {
        path,
        coeffs: coeffs[..=HARMONICS].to_vec(),
        channels,
        start,
    })
}

/// The DFT of one mesh cycle of `samples` per channel (X_0 the mean).
pub fn cycle_spectrum(samples: &[[f64; CHANNELS]]) -> Vec<[Complex<f64>; CHANNELS]> {
    let mut out = vec![[Complex::new(0.0, 0.0); CHANNELS]; HARMONICS + 1];
    for c in 0..CHANNELS {
        let x: Vec<f64> = samples.iter().map(|y| y[c]).collect();
        for (n, v) in single_sided_spectrum(&x)
            .into_iter()
            .take(HARMONICS + 1)
            .enumerate()
        {
            out[n][c] = v;
        }
    }
    out
}

/// The transient simulator from rest: SETTLE_CYCLES cycles, then one cycle
/// sampled at the grid's own `steps` per cycle (no step limit beyond the grid,
/// as in the periodic solvers).
pub fn simulate(
    system: &GearSystem,
    op: OperatingPoint,
    steps: usize,
    rk4: bool,
) -> (Vec<[Complex<f64>; CHANNELS]>, State) {
    let sim = Simulator::new(system, steps).with_max_step(1.0);
    let drive = DriveRamp::constant(op.speed_rpm, op.torque_nm);
    let dt = 1.0 / (system.mesh.pair.mesh_frequency_hz(op.speed_rpm) * steps as f64);
    let mut state = SimState::default();
    let mut samples = Vec::with_capacity(steps);
    let mut start = State::default();
    for (count, record) in [(SETTLE_CYCLES * steps, false), (steps, true)] {
        if record {
            start = state.state;
        }
        let mut sink = |y: &[f64; CHANNELS]| {
            if record {
                samples.push(*y)
            }
        };
        if rk4 {
            sim.advance_rk4(&mut state, &drive, dt, count, |_, y| sink(y));
        } else {
            sim.advance(&mut state, &drive, dt, count, sink);
        }
    }
    assert!((state.phase - (SETTLE_CYCLES + 1) as f64).abs() < 1e-9);
    (cycle_spectrum(&samples), start)
}

/// The RK4 peer from rest, sampled like [`simulate`]; its channels are the
/// DTE and the bearing forces k x + c ẋ of its states.
pub fn peer(
    system: &GearSystem,
    op: OperatingPoint,
    steps: usize,
) -> Option<(Vec<[Complex<f64>; CHANNELS]>, State)> {
    let peer = Rk4Peer::new(system, steps).ok()?;
    let f_m = system.mesh.pair.mesh_frequency_hz(op.speed_rpm);
    let piece = |cycles: f64| PeerPiece {
        seconds: cycles / f_m,
        speed_start_rpm: op.speed_rpm,
        speed_end_rpm: op.speed_rpm,
        torque_start_nm: op.torque_nm,
        torque_end_nm: op.torque_nm,
    };
    let (mut x, mut phase) = (PeerState::zeros(), 0.0);
    peer.run(&mut x, &mut phase, &[piece(SETTLE_CYCLES as f64)]);
    let (pair, b) = (&system.mesh.pair, &system.bearings);
    let elastic = |q: &[f64]| {
        let xi = pair.base_radius_p * q[2] - pair.base_radius_g * q[3];
        [q[0], q[1], xi, q[4], q[5]]
    };
    let start = State {
        pos: elastic(&x.as_slice()[..6]),
        vel: elastic(&x.as_slice()[6..]),
    };
    let mut samples = Vec::with_capacity(steps);
    for _ in 0..steps {
        let mut y = [0.0; CHANNELS];
        let z = elastic(&x.as_slice()[..6]);
        y[Channel::Dte as usize] = z[XI] + z[X_P] - z[X_G];
        y[Channel::BearingPy as usize] = b.ky_p * x[0] + b.cy_p * x[6];
        y[Channel::BearingPx as usize] = b.kx_p * x[1] + b.cx_p * x[7];
        y[Channel::BearingGx as usize] = b.kx_g * x[4] + b.cx_g * x[10];
        y[Channel::BearingGy as usize] = b.ky_g * x[5] + b.cy_g * x[11];
        samples.push(y);
        peer.run(&mut x, &mut phase, &[piece(1.0 / steps as f64)]);
    }
    Some((cycle_spectrum(&samples), start))
}

/// Every path's steady state of `model` at `steps` per cycle.
pub fn all_paths<A>(model: &TestModel<A>, steps: usize) -> Vec<Spectrum> {
    let (system, op) = (model.system(), operating_point(model));
    PATHS
        .iter()
        .filter_map(|&path| run(path, &system, op, steps))
        .collect()
}

/// Largest difference of any channel of `a` from `b`, relative to that
/// channel's peak in `b` (absolute where the peak is zero).
pub fn worst_relative_to_peak(a: &[[f64; CHANNELS]], b: &[[f64; CHANNELS]]) -> f64 {
    assert_eq!(a.len(), b.len());
    (0..CHANNELS)
        .map(|c| {
            let peak = b.iter().fold(0.0_f64, |m, y| m.max(y[c].abs()));
            let diff = a
                .iter()
                .zip(b)
                .fold(0.0_f64, |m, (x, y)| m.max((x[c] - y[c]).abs()));
            if peak > 0.0 {
                diff / peak
            } else {
                diff
            }
        })
        .fold(0.0, f64::max)
}

//! The built-in simulated test rig of the demo: a run-up 1000 → 5000 rpm with
//! torque steps 22.6 / 45.2 / 90.4 N·m and a surface-profile change mid-run.

use crate::messages::{Header, SurfaceProfile, Time};
use crate::pipeline::DriveSample;

/// The demo drive cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct RunUp {
    /// Length of the run, s.
    pub duration_s: f64,
    /// Speed at the start and at the end, rpm (linear in between).
    pub start_rpm: f64,
    pub end_rpm: f64,
    /// Torque steps, N·m, each held for an equal share of the run.
    pub torque_steps_nm: Vec<f64>,
    /// Rate of the rig's ShaftState messages, Hz.
    pub input_rate_hz: f64,
    /// When the pinion's surface changes, s.
    pub profile_change_s: f64,
}

impl Default for RunUp {
    fn default() -> Self {
        RunUp {
            duration_s: 12.0,
            start_rpm: 1000.0,
            end_rpm: 5000.0,
            torque_steps_nm: vec![22.6, 45.2, 90.4],
            input_rate_hz: 100.0,
            profile_change_s: 6.0,
        }
    }
}

impl RunUp {
    /// Speed (rpm) and torque (N·m) at time t (s).
    pub fn drive_at(&self, t: f64) -> (f64, f64) {
        let w = (t / self.duration_s).clamp(0.0, 1.0);
        let steps = self.torque_steps_nm.len().max(1);
        let step = ((w * steps as f64) as usize).min(steps - 1);
        (
            self.start_rpm + w * (self.end_rpm - self.start_rpm),
            self.torque_steps_nm.get(step).copied().unwrap_or(0.0),
        )
    }

    /// The index of the torque step in force at time t.
    pub fn step_at(&self, t: f64) -> usize {
        let steps = self.torque_steps_nm.len().max(1);
        (((t / self.duration_s).clamp(0.0, 1.0) * steps as f64) as usize).min(steps - 1)
    }

    /// Every ShaftState sample of the run, stamped from t = 0.
    pub fn samples(&self) -> Vec<DriveSample> {
        let n = (self.duration_s * self.input_rate_hz).round() as usize;
        (0..=n)
            .map(|k| {
                let time = k as f64 / self.input_rate_hz;
                let (speed_rpm, torque_nm) = self.drive_at(time);
                DriveSample {
                    time,
                    speed_rpm,
                    torque_nm,
                }
            })
            .collect()
    }

    /// The pinion's `SurfaceProfile` after the change, stamped `stamp`: a
    /// 1 µm sinusoidal undulation at mesh harmonic 2 (roll coordinate, φ = 0.5 rad).
    pub fn changed_profile(&self, stamp: Time) -> SurfaceProfile {
        SurfaceProfile {
            header: Header::new(stamp, "pinion"),
            gear: SurfaceProfile::PINION,
            kind: "sinusoidal".into(),
            amplitude_um: 1.0,
            harmonic: 2,
            coordinate: "roll".into(),
            phase_rad: 0.5,
            phase_distribution: "uniform".into(),
            ..SurfaceProfile::default()
        }
    }
}

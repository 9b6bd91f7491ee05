//! The block pipeline (shared by node, replay and demo) against the steady-state
//! analysis, and its handling of bad and missing input.

use gearnoise::analysis::analyze;
use gearnoise::config::ParamSet;
use gearnoise::dynamics::simulator::Integrator;
use gearnoise::dynamics::Method;
use gearnoise::excitation::{GearSide, ToothSurface};
use gearnoise::pipeline::{BlockOutcome, DriveSample, Interpolation, Pipeline, PipelineSettings};

fn sample(time: f64, speed_rpm: f64, torque_nm: f64) -> DriveSample {
    DriveSample {
        time,
        speed_rpm,
        torque_nm,
    }
}

fn run_steady(p: &ParamSet, seconds: f64) -> Pipeline {
    let mut pipe = Pipeline::new(&p.typed(), PipelineSettings::default()).unwrap();
    let (rpm, torque) = (p.f64("operating.speed_rpm"), p.f64("operating.torque_nm"));
    pipe.push_drive(sample(0.0, rpm, torque)).unwrap();
    while pipe.time() < seconds {
        let t = pipe.time();
        pipe.push_drive(sample(t, rpm, torque)).unwrap();
        assert!(matches!(pipe.step_block(), BlockOutcome::Block(_)));
    }
    pipe
}

#[test]
fn order_tracked_levels_of_a_steady_input_match_the_steady_state_analysis() {
    for sets in [
        vec![],
        vec![
            "undulation.pinion.kind=sinusoidal",
            "undulation.pinion.harmonic=3",
        ],
    ] {
        let mut p = ParamSet::nasa_glenn();
        for s in &sets {
            p.apply_set(s).unwrap();
        }
        let pipe = run_steady(&p, 0.4);
        let live = pipe.harmonics().expect("window full after 0.4 s");
        let steady = analyze(&p, Method::Shooting).unwrap();
        assert_eq!(live.harmonics.len(), 5);
        for (l, s) in live.harmonics.iter().zip(&steady.harmonics) {
            let (a, b) = (l.spl.unwrap(), s.spl_db.unwrap());
            assert!(
                (a.x - b.x).abs() < 0.5 && (a.y - b.y).abs() < 0.5,
                "{sets:?} n={}: {a:?} vs {b:?}",
                l.order
            );
            // In fact far closer than the 0.5 dB the node must meet.
            assert!(
                (a.x - b.x).abs() < 0.05,
                "{sets:?} n={}: {} vs {}",
                l.order,
                a.x,
                b.x
            );
        }
    }
}

#[test]
fn blocks_follow_a_speed_ramp_and_keep_the_mesh_phase() {
    let p = ParamSet::nasa_glenn();
    let mut pipe = Pipeline::new(&p.typed(), PipelineSettings::default()).unwrap();
    let rpm = |t: f64| 1000.0 + 4000.0 * t; // 4000 rpm/s
    let mut last_phase = 0.0;
    for _ in 0..50 {
        let t = pipe.time();
        pipe.push_drive(sample(t, rpm(t), 22.6)).unwrap();
        let BlockOutcome::Block(b) = pipe.step_block() else {
            panic!("stale")
        };
        assert!((b.speed_rpm - rpm(t)).abs() < 1e-9);
        assert_eq!(b.start_time, t);
        assert!(b.mesh_phase >= last_phase);
        last_phase = b.mesh_phase;
        assert_eq!(b.accel[0].len(), 512);
        assert!(b
            .accel
            .iter()
            .chain(&b.bearing_force)
            .flatten()
            .all(|v| v.is_finite()));
    }
    // Held input: Φ = Σ z_p/60 · rpm_k · 10 ms.
    let expected: f64 = (0..50)
        .map(|k| 28.0 / 60.0 * rpm(k as f64 * 0.01) * 0.01)
        .sum();
    assert!((pipe.time() - 0.5).abs() < 1e-9);
    let BlockOutcome::Block(b) = ({
        pipe.push_drive(sample(0.5, rpm(0.5), 22.6)).unwrap();
        pipe.step_block()
    }) else {
        panic!()
    };
    assert!(
        (b.mesh_phase - expected).abs() < 1e-6,
        "{} vs {expected}",
        b.mesh_phase
    );
}

#[test]
fn bad_input_is_rejected_counted_and_the_last_good_input_stays() {
    let p = ParamSet::nasa_glenn();
    let mut pipe = Pipeline::new(&p.typed(), PipelineSettings::default()).unwrap();
    pipe.push_drive(sample(0.0, 3000.0, 22.6)).unwrap();
    let mut rejected = std::collections::BTreeMap::new();
    for bad in [
        sample(0.001, f64::NAN, 22.6),
        sample(0.001, -5.0, 22.6),
        sample(0.001, 1e6, 22.6),
        sample(0.001, 3000.0, f64::INFINITY),
        sample(0.001, 3000.0, -1.0),
        sample(-1.0, 3000.0, 22.6),
    ] {
        let e = pipe.push_drive(bad).unwrap_err();
        assert!(!e.to_string().is_empty());
        *rejected.entry(e.field()).or_insert(0) += 1;
    }
    let expected = [("speed_rpm", 3), ("stamp", 1), ("torque_nm", 2)];
    assert_eq!(rejected, std::collections::BTreeMap::from(expected));
    let BlockOutcome::Block(b) = pipe.step_block() else {
        panic!()
    };
    assert_eq!(b.speed_rpm, 3000.0);
}

#[test]
fn outputs_stop_when_the_input_goes_stale_and_resume_when_it_returns() {
    let p = ParamSet::nasa_glenn();
    let mut pipe = Pipeline::new(&p.typed(), PipelineSettings::default()).unwrap();
    assert!(
        matches!(pipe.step_block(), BlockOutcome::Stale { .. }),
        "no input at all"
    );
    pipe.push_drive(sample(0.0, 3000.0, 22.6)).unwrap();
    let mut stale = 0;
    for _ in 0..80 {
        if let BlockOutcome::Stale { input_age_s } = pipe.step_block() {
            assert!(input_age_s > 0.5);
            stale += 1;
        }
    }
    // Blocks starting at 0..0.5 s are fresh (51, or 50 if rounding puts the
    // 0.5 s block start a hair past the timeout), then stale.
    assert!((29..=30).contains(&stale), "{stale} stale blocks");
    let t = pipe.time();
    pipe.push_drive(sample(t, 3000.0, 22.6)).unwrap();
    assert!(matches!(pipe.step_block(), BlockOutcome::Block(_)));
}

/// A harmonic report gives the window's mean speed and torque (HarmonicSpl.msg),
/// not the input at its end: across a step from 3000 rpm / 22.6 N·m to
/// 3600 rpm / 45.2 N·m at 0.5 s, the window of R revolutions ending at t_e
/// started at t_s with 50 (0.5 − t_s) + 60 (t_e − 0.5) = R revolutions.
#[test]
fn harmonic_reports_give_the_window_means_of_speed_and_torque() {
    let p = ParamSet::nasa_glenn();
    let settings = PipelineSettings::default();
    let (revs, teeth) = (settings.revolutions as f64, 28.0);
    let mut pipe = Pipeline::new(&p.typed(), settings).unwrap();
    pipe.push_drive(sample(0.0, 3000.0, 22.6)).unwrap();
    pipe.push_drive(sample(0.5, 3600.0, 45.2)).unwrap();
    let mut checked = 0;
    while pipe.time() < 0.62 {
        assert!(matches!(pipe.step_block(), BlockOutcome::Block(_)));
        let Some(r) = pipe.harmonics() else { continue };
        let t_e = r.time - 1.0 / 51_200.0;
        let t_s = if t_e <= 0.5 {
            t_e - revs / 50.0
        } else {
            0.5 - (revs - 60.0 * (t_e - 0.5)) / 50.0
        };
        let span = t_e - t_s;
        let rpm = 60.0 * revs / span;
        let torque = if t_s >= 0.5 {
            45.2
        } else {
            (22.6 * (0.5 - t_s).min(span) + 45.2 * (t_e - 0.5).max(0.0)) / span
        };
        assert!(
            (r.speed_rpm - rpm).abs() < 1e-6 * rpm,
            "{} vs {rpm} at {}",
            r.speed_rpm,
            r.time
        );
        assert!(
            (r.torque_nm - torque).abs() < 1e-6 * torque,
            "{} vs {torque}",
            r.torque_nm
        );
        let f_m = r.speed_rpm * teeth / 60.0;
        assert!((r.mesh_frequency_hz - f_m).abs() < 1e-9 * f_m);
        checked += 1;
    }
    // Reports before, across and after the step.
    assert!(checked > 20, "{checked}");
}

/// Skipping stale blocks at once leaves the pipeline exactly where stepping
/// them one by one does: same model time (bits), same input age, and the
/// same outputs once the input returns.
#[test]
fn skipping_stale_blocks_equals_stepping_them() {
    let p = ParamSet::nasa_glenn();
    let mut stepped = Pipeline::new(&p.typed(), PipelineSettings::default()).unwrap();
    stepped.push_drive(sample(0.0, 3000.0, 22.6)).unwrap();
    // Past the 0.5 s input timeout: from here on every block is stale.
    for _ in 0..60 {
        stepped.step_block();
    }
    assert!(stepped.stale_until_new_input());
    let mut skipped = stepped.clone();
    let mut age = f64::NAN;
    for _ in 0..1234 {
        match stepped.step_block() {
            BlockOutcome::Stale { input_age_s } => age = input_age_s,
            BlockOutcome::Block(_) => panic!("a block computed on a stale input"),
        }
    }
    assert_eq!(skipped.skip_stale_blocks(1234).to_bits(), age.to_bits());
    assert_eq!(skipped.time().to_bits(), stepped.time().to_bits());
    let t = stepped.time();
    for pipe in [&mut stepped, &mut skipped] {
        pipe.push_drive(sample(t + 1e-3, 3500.0, 45.2)).unwrap();
        assert!(!pipe.stale_until_new_input());
    }
    for _ in 0..5 {
        assert_eq!(stepped.step_block(), skipped.step_block());
    }
}

#[test]
fn a_new_surface_profile_takes_effect_without_a_jump_in_the_state() {
    let p = ParamSet::nasa_glenn();
    let mut pipe = run_steady(&p, 0.3);
    let pair = pipe.system().mesh.pair;
    let rough = ToothSurface::uniform_sine(
        GearSide::Pinion,
        28,
        gearnoise::excitation::Coordinate::Roll,
        2e-6,
        2.0 * std::f64::consts::PI * 2.0 / pair.base_pitch,
        0.0,
    );
    let before = pipe.harmonics().unwrap();
    pipe.set_surface(rough);
    let t = pipe.time();
    pipe.push_drive(sample(t, 4875.0, 22.6)).unwrap();
    let BlockOutcome::Block(b) = pipe.step_block() else {
        panic!()
    };
    // The DTE stays continuous across the switch: no sample-to-sample step larger
    // than the steady motion makes.
    let steps: Vec<f64> = b.dte_um.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let typical = steps.iter().sum::<f64>() / steps.len() as f64;
    assert!(
        steps.iter().all(|s| *s < 10.0 * typical + 1e-3),
        "jump in DTE"
    );
    let mut last = None;
    for _ in 0..40 {
        let t = pipe.time();
        pipe.push_drive(sample(t, 4875.0, 22.6)).unwrap();
        pipe.step_block();
        last = pipe.harmonics();
    }
    let after = last.unwrap();
    let rise = after.harmonics[1].spl.unwrap().x - before.harmonics[1].spl.unwrap().x;
    assert!(
        rise > 3.0,
        "harmonic 2 should rise with a harmonic-2 undulation, rose {rise} dB"
    );
}

#[test]
fn a_new_surface_switches_at_the_engagement_even_when_the_speed_changes_before_it() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("operating.speed_rpm=3000").unwrap();
    let pipe = run_steady(&p, 0.2);
    let (t, dt) = (pipe.time(), 1.0 / 51_200.0);
    // The block's start phase does not depend on its inputs.
    let mut probe = pipe.clone();
    probe.push_drive(sample(t, 3000.0, 22.6)).unwrap();
    let BlockOutcome::Block(b) = probe.step_block() else {
        panic!()
    };
    let phase0 = b.mesh_phase;
    let engagement = phase0.floor() + 1.0;
    let rate = |rpm: f64| 28.0 * rpm / 60.0; // mesh cycles per second
    let to_engagement = (engagement - phase0) / rate(3000.0);
    assert!(
        to_engagement > 8.0 * dt,
        "set-up: the engagement is {to_engagement} s away"
    );
    // The speed doubles half-way to the engagement.
    let change = t + 0.5 * to_engagement;
    let first_fast = ((change - t) / dt - 1e-6).ceil() as usize;
    let phase_at = |j: usize| {
        if j < first_fast {
            phase0 + rate(3000.0) * j as f64 * dt
        } else {
            phase0
                + rate(3000.0) * first_fast as f64 * dt
                + rate(6000.0) * (j - first_fast) as f64 * dt
        }
    };
    let expected = (0..512).find(|&j| phase_at(j) >= engagement).unwrap();
    // The same block with and without a new (strongly undulated) pinion surface.
    let pair = pipe.system().mesh.pair;
    let rough = ToothSurface::uniform_sine(
        GearSide::Pinion,
        28,
        gearnoise::excitation::Coordinate::Roll,
        5e-6,
        2.0 * std::f64::consts::PI / pair.base_pitch,
        0.0,
    );
    let block = |surface: Option<ToothSurface>| {
        let mut pipe = pipe.clone();
        if let Some(s) = surface {
            pipe.set_surface(s);
        }
        pipe.push_drive(sample(t, 3000.0, 22.6)).unwrap();
        pipe.push_drive(sample(change, 6000.0, 22.6)).unwrap();
        match pipe.step_block() {
            BlockOutcome::Block(b) => b.accel[0].clone(),
            BlockOutcome::Stale { .. } => panic!("stale"),
        }
    };
    let (old, new) = (block(None), block(Some(rough)));
    let peak = old.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let first_changed = old
        .iter()
        .zip(&new)
        .position(|(a, b)| (a - b).abs() > 1e-3 * peak)
        .expect("the new surface shows");
    assert_eq!(
        first_changed, expected,
        "switched at sample {first_changed}, the engagement is at sample {expected} (speed change at {first_fast})"
    );
}

#[test]
fn after_a_gap_no_block_runs_on_the_stale_speed() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("operating.speed_rpm=3000").unwrap();
    let mut pipe = run_steady(&p, 0.1);
    // The input stops for 1 s (> node.input_timeout_s), then returns at 4000 rpm
    // stamped 3 ms into a block.
    let mut stale = 0;
    while pipe.time() < 1.1 {
        if let BlockOutcome::Stale { .. } = pipe.step_block() {
            stale += 1;
        }
    }
    assert!(stale >= 45, "{stale} stale blocks in the gap");
    let t = pipe.time();
    pipe.push_drive(sample(t + 0.003, 4000.0, 22.6)).unwrap();
    // That block would start on the speed from before the gap: skipped.
    match pipe.step_block() {
        BlockOutcome::Stale { input_age_s } => assert!(input_age_s > 0.9, "{input_age_s}"),
        BlockOutcome::Block(b) => panic!("computed on {} rpm from 1 s ago", b.speed_rpm),
    }
    // The next starts on the new speed.
    pipe.push_drive(sample(pipe.time(), 4000.0, 22.6)).unwrap();
    let BlockOutcome::Block(b) = pipe.step_block() else {
        panic!("still stale")
    };
    assert_eq!(b.speed_rpm, 4000.0);
}

#[test]
fn one_propagator_per_operating_point_and_one_stage_grid_per_torque() {
    let builds = |sets: &[&str], drive: &[(f64, f64)]| {
        let mut p = ParamSet::nasa_glenn();
        for s in sets {
            p.apply_set(s).unwrap();
        }
        let mut pipe = Pipeline::new(&p.typed(), rk4_settings()).unwrap();
        for &(rpm, torque) in drive {
            // Two blocks at each operating point.
            for _ in 0..2 {
                let t = pipe.time();
                pipe.push_drive(sample(t, rpm, torque)).unwrap();
                assert!(matches!(pipe.step_block(), BlockOutcome::Block(_)));
            }
        }
        let b = pipe.propagator_builds();
        (b.tables, b.stage_grids)
    };
    let run_up = [
        (2000.0, 22.6),
        (2500.0, 22.6),
        (3000.0, 22.6),
        (3000.0, 45.2),
    ];
    // Coulomb friction: the stage points serve every speed at a torque.
    assert_eq!(builds(&[], &run_up), (4, 2));
    // EHL friction depends on the speed: a grid per table.
    assert_eq!(builds(&["friction.model=xu_ehl"], &run_up), (4, 4));
    // Held: built once.
    assert_eq!(builds(&[], &[(4875.0, 22.6); 5]), (1, 1));
}

/// The default settings on the RK4 paths (`analysis.integrator = rk4`): what
/// propagator builds and the step cap are about.
fn rk4_settings() -> PipelineSettings {
    PipelineSettings {
        integrator: Integrator::Rk4,
        ..PipelineSettings::default()
    }
}

/// A clock that advances one second per reading (so every timed build takes
/// a whole number of seconds, at least one).
fn ticking_clock() -> f64 {
    static TICKS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    TICKS.fetch_add(1, std::sync::atomic::Ordering::Relaxed) as f64
}

#[test]
fn build_timing_uses_the_lent_clock_and_leaves_results_alone() {
    let run = |clock: bool| {
        let mut pipe = Pipeline::new(&ParamSet::nasa_glenn().typed(), rk4_settings()).unwrap();
        if clock {
            pipe.time_builds_with(ticking_clock);
        }
        let mut blocks = Vec::new();
        for rpm in [2000.0, 2500.0, 2500.0] {
            let t = pipe.time();
            pipe.push_drive(sample(t, rpm, 22.6)).unwrap();
            let BlockOutcome::Block(b) = pipe.step_block() else {
                panic!("stale")
            };
            blocks.push(b);
        }
        (blocks, pipe.propagator_builds())
    };
    let (untimed, plain) = run(false);
    let (timed, counted) = run(true);
    assert_eq!(untimed, timed, "timing changed the outputs");
    assert_eq!((plain.tables, plain.stage_grids), (2, 1));
    assert_eq!((counted.tables, counted.stage_grids), (2, 1));
    assert_eq!((plain.table_seconds, plain.grid_seconds), (0.0, 0.0));
    // Two table builds and one grid build, each timed by two readings.
    assert!(counted.table_seconds >= 2.0, "{counted:?}");
    assert!(counted.grid_seconds >= 1.0, "{counted:?}");
}

/// a_px of 40 ms at 1000 → 1300 rpm (held per block, or linear between
/// inputs), with steps no longer than `max_step_us` and only 16 steps per
/// cycle, so that the step cap alone sets the step length.
fn low_speed_accel(max_step_us: f64, interpolation: Interpolation) -> Vec<f64> {
    let settings = PipelineSettings {
        steps_per_cycle: 16,
        max_step_seconds: max_step_us * 1e-6,
        interpolation,
        ..rk4_settings()
    };
    let mut pipe = Pipeline::new(&ParamSet::nasa_glenn().typed(), settings).unwrap();
    // Every input up front (10 ms apart), so that linear interpolation ramps
    // each block from one to the next.
    for (k, rpm) in [1000.0, 1100.0, 1200.0, 1300.0, 1300.0, 1300.0]
        .iter()
        .enumerate()
    {
        pipe.push_drive(sample(0.01 * k as f64, *rpm, 22.6))
            .unwrap();
    }
    let mut accel = Vec::new();
    for _ in 0..5 {
        let BlockOutcome::Block(b) = pipe.step_block() else {
            panic!("stale")
        };
        accel.extend_from_slice(&b.accel[0]);
    }
    accel
}

/// RMS of the difference relative to the RMS of `reference`.
fn relative_rms(a: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(a.len(), reference.len());
    let diff: f64 = a.iter().zip(reference).map(|(x, r)| (x - r).powi(2)).sum();
    let norm: f64 = reference.iter().map(|r| r * r).sum();
    (diff / norm).sqrt()
}

#[test]
fn the_longest_step_sets_the_low_speed_accuracy_at_fourth_order() {
    for interpolation in [Interpolation::Hold, Interpolation::Linear] {
        let reference = low_speed_accel(0.625, interpolation);
        let errors: Vec<f64> = [20.0, 10.0, 5.0]
            .iter()
            .map(|&us| relative_rms(&low_speed_accel(us, interpolation), &reference))
            .collect();
        println!("{interpolation:?}: relative RMS error at 20 / 10 / 5 µs: {errors:?}");
        for w in errors.windows(2) {
            assert!(w[0] > 8.0 * w[1], "{interpolation:?}: {errors:?}");
        }
    }
}

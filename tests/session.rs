//! The session core shared by the node, replay and the demo: its outputs
//! depend only on (receive time, message) pairs, never on when or how often
//! the caller advances it; bad input is rejected, counted and survived.

use gearnoise::config::ParamSet;
use gearnoise::ros::{Header, JointState, ShaftState, SurfaceProfile, Time};
use gearnoise::session::parameter_events::live_changes;
use gearnoise::session::{Emitted, Input, Output, Received, Session};

const T0: u64 = 1_800_000_000_123_456_789;
const MS: u64 = 1_000_000;

fn shaft(t_ns: u64, speed_rpm: f64, torque_nm: f64) -> Received {
    Received {
        receive_ns: t_ns,
        input: Input::Shaft(ShaftState {
            header: Header::new(Time::from_nanos(t_ns as i64), "pinion"),
            speed_rpm,
            torque_nm,
        }),
    }
}

/// A 400 ms run: 1 kHz speed samples ramping 3000 → 3400 rpm at 45.2 N·m.
fn ramp_inputs() -> Vec<Received> {
    (0..400)
        .map(|k| shaft(T0 + k * MS, 3000.0 + k as f64, 45.2))
        .collect()
}

/// Offer `inputs` and advance at the given instants (plus a final one).
fn run(session: &mut Session, inputs: &[Received], ticks: &[u64], end: u64) -> Vec<Emitted> {
    let mut out = Vec::new();
    let mut next = 0;
    for &now in ticks.iter().chain([end].iter()) {
        while next < inputs.len() && inputs[next].receive_ns <= now {
            session.receive(inputs[next].clone());
            next += 1;
        }
        session.advance_to(now, |e| out.push(e));
    }
    out
}

#[test]
fn outputs_do_not_depend_on_how_the_caller_advances() {
    let p = ParamSet::nasa_glenn();
    let inputs = ramp_inputs();
    let end = T0 + 400 * MS;
    // Replay-like: advance just before each input.
    let fine: Vec<u64> = inputs.iter().map(|r| r.receive_ns - 1).collect();
    // Live-like: a jittery 3–17 ms timer, late by up to a block.
    let mut jittery = Vec::new();
    let mut t = T0;
    let mut k = 0u64;
    while t < end {
        k = (k * 7 + 3) % 15;
        t += (3 + k) * MS;
        jittery.push(t);
    }
    let a = run(&mut Session::new(&p).unwrap(), &inputs, &fine, end);
    let b = run(&mut Session::new(&p).unwrap(), &inputs, &jittery, end);
    let c = run(&mut Session::new(&p).unwrap(), &inputs, &[], end);
    assert!(a.len() > 30, "{} outputs", a.len());
    assert_eq!(a, b, "jittery advancing changed the outputs");
    assert_eq!(a, c, "advancing once changed the outputs");
    let blocks = a
        .iter()
        .filter(|e| matches!(e.output, Output::Vibration(_)))
        .count();
    // Blocks start at the first stamp; the last one ends at `end`.
    assert_eq!(blocks, 40);
    let Output::Vibration(first) = &a[0].output else {
        panic!("first output is not a block")
    };
    assert_eq!(first.header.stamp.as_nanos() as u64, T0);
    assert_eq!(a[0].at_ns, T0 + 10 * MS);
    // The ramp is tracked: each block carries the speed in force at its start.
    let speeds: Vec<f64> = a
        .iter()
        .filter_map(|e| match &e.output {
            Output::Vibration(b) => Some(b.speed_rpm),
            _ => None,
        })
        .collect();
    assert_eq!(speeds[0], 3000.0);
    assert_eq!(speeds[10], 3100.0);
}

#[test]
fn joint_state_drives_like_shaft_state() {
    let p = ParamSet::nasa_glenn();
    let via_shaft: Vec<Received> = (0..100).map(|k| shaft(T0 + k * MS, 4875.0, 22.6)).collect();
    let omega = 4875.0 * 2.0 * std::f64::consts::PI / 60.0;
    let via_joint: Vec<Received> = (0..100)
        .map(|k| Received {
            receive_ns: T0 + k * MS,
            input: Input::Joint(JointState {
                header: Header::new(Time::from_nanos((T0 + k * MS) as i64), ""),
                name: vec!["gear_shaft".into(), "pinion_shaft".into()],
                position: vec![],
                velocity: vec![1.0, omega],
                effort: vec![0.0, 22.6],
            }),
        })
        .collect();
    let end = T0 + 100 * MS;
    let a = run(&mut Session::new(&p).unwrap(), &via_shaft, &[], end);
    let b = run(&mut Session::new(&p).unwrap(), &via_joint, &[], end);
    assert_eq!(a.len(), b.len());
    let px = |e: &Emitted| match &e.output {
        Output::Vibration(b) => b.accel_px.clone(),
        _ => vec![],
    };
    for (x, y) in a.iter().zip(&b) {
        for (u, v) in px(x).iter().zip(px(y)) {
            assert!((u - v).abs() <= 1e-9 * u.abs().max(1.0), "{u} vs {v}");
        }
    }
}

#[test]
fn bad_inputs_are_rejected_counted_and_survived() {
    let p = ParamSet::nasa_glenn();
    let mut session = Session::new(&p).unwrap();
    let mut inputs: Vec<Received> = (0..200).map(|k| shaft(T0 + k * MS, 4000.0, 45.2)).collect();
    inputs[20] = shaft(T0 + 20 * MS, f64::NAN, 45.2);
    inputs[30] = shaft(T0 + 30 * MS, -5.0, 45.2);
    inputs[40] = shaft(T0 + 40 * MS, 4000.0, 1e6);
    // Stamped 5 s before it was received.
    let mut stale_stamp = shaft(T0 + 50 * MS, 4000.0, 45.2);
    if let Input::Shaft(m) = &mut stale_stamp.input {
        m.header.stamp = Time::from_nanos((T0 - 5_000 * MS) as i64);
    }
    inputs[50] = stale_stamp;
    // A random-phase profile with the wrong number of per-tooth phases.
    inputs.insert(
        60,
        Received {
            receive_ns: T0 + 60 * MS,
            input: Input::Profile(SurfaceProfile {
                header: Header::new(Time::from_nanos((T0 + 60 * MS) as i64), "pinion"),
                gear: SurfaceProfile::PINION,
                kind: "random_phase".into(),
                amplitude_um: 1.0,
                harmonic: 1,
                coordinate: "roll".into(),
                phase_distribution: "uniform".into(),
                phases_rad: vec![0.1, 0.2, 0.3],
                ..SurfaceProfile::default()
            }),
        },
    );
    let out = run(&mut session, &inputs, &[], T0 + 200 * MS);
    let blocks = out
        .iter()
        .filter(|e| matches!(e.output, Output::Vibration(_)))
        .count();
    assert_eq!(blocks, 20, "the node kept running on the last good input");
    let h = session.health();
    for key in [
        "shaft_state.speed_rpm",
        "shaft_state.torque_nm",
        "shaft_state.header.stamp",
        "surface_profile.undulation.pinion.phases_rad",
    ] {
        assert!(
            h.rejected.contains_key(key),
            "{key} not counted: {:?}",
            h.rejected
        );
    }
    assert_eq!(h.rejected["shaft_state.speed_rpm"], 2);
    let rejections = session.take_rejections();
    assert_eq!(rejections.len(), 5);
    let torque = rejections.iter().find(|r| r.field == "torque_nm").unwrap();
    assert!(torque.reason.contains("10000"), "{}", torque.reason);
    let stamp = rejections
        .iter()
        .find(|r| r.field == "header.stamp")
        .unwrap();
    assert!(
        stamp.reason.contains("node.max_stamp_skew_s"),
        "{}",
        stamp.reason
    );
    assert!(session.take_rejections().is_empty());
}

#[test]
fn outputs_stop_while_the_speed_input_is_stale_and_resume() {
    let p = ParamSet::nasa_glenn();
    let mut session = Session::new(&p).unwrap();
    // 100 ms of input, a 1 s gap, then 100 ms more.
    let inputs: Vec<Received> = (0..100)
        .chain(1100..1200)
        .map(|k| shaft(T0 + k * MS, 4000.0, 45.2))
        .collect();
    let mut out = run(&mut session, &inputs[..100], &[], T0 + 1000 * MS);
    assert!(session.health().stale, "{:?}", session.health());
    let during = out.len();
    out.extend(run(&mut session, &inputs[100..], &[], T0 + 1200 * MS));
    assert!(!session.health().stale);
    let stamps: Vec<u64> = out
        .iter()
        .filter_map(|e| match &e.output {
            Output::Vibration(b) => Some(b.header.stamp.as_nanos() as u64 - T0),
            _ => None,
        })
        .collect();
    // Blocks up to the timeout (0.5 s after the last input), none in the rest of
    // the gap; they resume with the block whose end the new input arrives at.
    assert!(
        stamps.iter().all(|&t| !(600 * MS..1090 * MS).contains(&t)),
        "{stamps:?}"
    );
    assert!(stamps.iter().any(|&t| t >= 1100 * MS), "did not resume");
    assert!(during > 0);
    assert!(session.health().stale_blocks > 0);
}

#[test]
fn order_tracked_levels_of_a_steady_input_match_the_periodic_steady_state() {
    use gearnoise::analysis::analyze;
    use gearnoise::dynamics::Method;
    for sets in [
        &["operating.speed_rpm=4875"][..],
        &["operating.speed_rpm=3000", "operating.torque_nm=45.2"][..],
    ] {
        let mut p = ParamSet::nasa_glenn();
        for s in sets {
            p.apply_set(s).unwrap();
        }
        let (rpm, torque) = (p.f64("operating.speed_rpm"), p.f64("operating.torque_nm"));
        let steady = analyze(&p, Method::Shooting).unwrap();
        let inputs: Vec<Received> = (0..150)
            .map(|k| shaft(T0 + k * 10 * MS, rpm, torque))
            .collect();
        let out = run(&mut Session::new(&p).unwrap(), &inputs, &[], T0 + 1500 * MS);
        let Some(Output::Harmonics(last)) = out
            .iter()
            .rev()
            .map(|e| &e.output)
            .find(|o| matches!(o, Output::Harmonics(_)))
        else {
            panic!("no harmonic report")
        };
        for (tracked, row) in last.harmonics.iter().zip(&steady.harmonics) {
            let spl = row.spl_db.unwrap();
            let (dx, dy) = (tracked.spl_px_db - spl.x, tracked.spl_py_db - spl.y);
            assert!(
                dx.abs() < 0.5 && dy.abs() < 0.5,
                "{sets:?} harmonic {}: tracked {:.2}/{:.2} dB vs steady state {:.2}/{:.2} dB",
                tracked.order,
                tracked.spl_px_db,
                tracked.spl_py_db,
                spl.x,
                spl.y
            );
        }
    }
}

#[test]
fn an_input_takes_effect_inside_the_block_it_arrives_in() {
    let p = ParamSet::nasa_glenn();
    // 4000 rpm from T0; 4500 rpm stamped (and received) 15 ms later, mid-block.
    let inputs = vec![
        shaft(T0, 4000.0, 22.6),
        shaft(T0 + 15 * MS, 4500.0, 22.6),
        shaft(T0 + 40 * MS, 4500.0, 22.6),
    ];
    let out = run(&mut Session::new(&p).unwrap(), &inputs, &[], T0 + 40 * MS);
    let blocks: Vec<_> = out
        .iter()
        .filter_map(|e| match &e.output {
            Output::Vibration(b) => Some((e.at_ns, b.clone())),
            _ => None,
        })
        .collect();
    assert_eq!(blocks.len(), 4);
    // The block [10, 20) ms is published at its end, 5 ms after the input arrived …
    assert_eq!(blocks[1].0, T0 + 20 * MS);
    // … and runs 5 ms at 4000 rpm, then 5 ms at 4500 rpm: z_p n/60 · t cycles.
    let advance = blocks[2].1.mesh_phase - blocks[1].1.mesh_phase;
    let want = 28.0 / 60.0 * (4000.0 * 0.005 + 4500.0 * 0.005);
    assert!((advance - want).abs() < 1e-9, "{advance} vs {want}");
    assert_eq!(blocks[2].1.speed_rpm, 4500.0);
}

/// An event of node `node` at `t_ns` setting `node.max_speed_rpm`.
fn max_speed_event(t_ns: u64, node: &str, rpm: f64) -> Received {
    let mut old = ParamSet::nasa_glenn();
    old.apply_set("node.max_speed_rpm=1").unwrap();
    let mut new = ParamSet::nasa_glenn();
    new.apply_set("node.max_speed_rpm=2").unwrap();
    let mut event = live_changes(node, Time::from_nanos(t_ns as i64), &old, &new).unwrap();
    assert_eq!(event.changed_parameters.len(), 1);
    // (Set directly, so that a value out of range can be sent too.)
    event.changed_parameters[0].value.double_value = rpm;
    Received {
        receive_ns: t_ns,
        input: Input::Parameters(event),
    }
}

#[test]
fn a_live_limit_change_applies_from_its_receive_time_and_only_for_this_node() {
    let p = ParamSet::nasa_glenn();
    // The ramp 3000 → 3400 rpm; at 200 ms the speed limit drops to 3100 rpm.
    let run_with = |node: Option<&str>, event_node: &str, rpm: f64| {
        let mut inputs = ramp_inputs();
        inputs.insert(200, max_speed_event(T0 + 200 * MS - 1, event_node, rpm));
        let mut s = Session::new(&p).unwrap();
        s.set_node_name(node.map(str::to_string));
        let ticks: Vec<u64> = inputs.iter().map(|r| r.receive_ns - 1).collect();
        let out = run(&mut s, &inputs, &ticks, T0 + 400 * MS);
        (out, s.health().rejected, s.take_rejections())
    };
    let (plain, none, _) = run_with(None, "/gearnoise", 3100.0);
    assert!(none.is_empty(), "{none:?}");
    // This node's event: every later input above 3100 rpm is rejected (the
    // ramp passes 3100 at 100 ms, so all 200 after the change).
    let (limited, rejected, details) = run_with(Some("/gearnoise"), "/gearnoise", 3100.0);
    assert_eq!(
        rejected.get("shaft_state.speed_rpm"),
        Some(&200),
        "{rejected:?}"
    );
    assert!(details.iter().all(|r| r.receive_ns >= T0 + 200 * MS));
    assert_ne!(plain, limited);
    // Another node's event changes nothing.
    let (other, rejected, _) = run_with(Some("/gearnoise"), "/someone_else", 3100.0);
    assert!(rejected.is_empty(), "{rejected:?}");
    assert_eq!(other, plain);
    // A value out of range is rejected, naming the parameter, and the limit stays.
    let (kept, rejected, details) = run_with(Some("/gearnoise"), "/gearnoise", -5.0);
    assert_eq!(
        rejected.get("parameter_events.node.max_speed_rpm"),
        Some(&1),
        "{rejected:?}"
    );
    assert!(
        details[0].reason.contains("node.max_speed_rpm"),
        "{details:?}"
    );
    assert_eq!(kept, plain);
}

/// A gap in the input (a rig paused for a night, or a bad stamp) costs no
/// time: the stale blocks across it are skipped at once, counted as if
/// stepped, and the outputs around it are those of a caller that advanced
/// block by block.
#[test]
fn a_long_gap_in_the_input_is_skipped_at_once() {
    let p = ParamSet::nasa_glenn();
    let gap = 30_000 * MS;
    let mut inputs = ramp_inputs();
    inputs.extend((0..100).map(|k| shaft(T0 + gap + k * MS, 3500.0, 45.2)));
    let end = T0 + gap + 100 * MS;
    let every_block: Vec<u64> = (1..(gap + 100 * MS) / (10 * MS))
        .map(|k| T0 + k * 10 * MS)
        .collect();
    let (mut stepwise, mut at_once) = (Session::new(&p).unwrap(), Session::new(&p).unwrap());
    let a = run(&mut stepwise, &inputs, &every_block, end);
    let b = run(&mut at_once, &inputs, &[], end);
    assert_eq!(a, b);
    assert_eq!(stepwise.health(), at_once.health());
    let h = at_once.health();
    // Of the 30 s before the input resumes, 0.4 s of input + the 0.5 s
    // timeout are computed, the rest is stale.
    assert!((2905..=2915).contains(&h.stale_blocks), "{h:?}");
    let after = b.iter().filter(|e| e.at_ns > T0 + gap).count();
    assert!(after >= 9, "outputs resume after the gap: {after}");

    // Ten years (a stamp must stay below 2038): as quick, and every block
    // of it counted.
    let years = 10 * 365 * 86_400_000 * MS;
    let mut far = Session::new(&p).unwrap();
    let late = [shaft(T0, 3000.0, 22.6), shaft(T0 + years, 3000.0, 22.6)];
    let out = run(&mut far, &late, &[], T0 + years + 50 * MS);
    let h = far.health();
    let expected = years / (10 * MS);
    assert!(h.stale_blocks.abs_diff(expected) <= 60, "{h:?}");
    assert!(
        out.iter().any(|e| e.at_ns > T0 + years),
        "blocks after the gap: {h:?}"
    );
}

/// A rejected value of any length is quoted as a bounded, escaped snippet: a 1 MB `kind`
/// (with a control character in it) gives a reason of at most a few hundred bytes that
/// says how long the value was.
#[test]
fn a_huge_rejected_value_is_quoted_as_a_bounded_escaped_snippet() {
    let p = ParamSet::nasa_glenn();
    let mut session = Session::new(&p).unwrap();
    let huge = format!("\u{1b}[2J{}", "k".repeat(1 << 20));
    session.receive(Received {
        receive_ns: T0,
        input: Input::Profile(SurfaceProfile {
            header: Header::new(Time::from_nanos(T0 as i64), "pinion"),
            gear: SurfaceProfile::PINION,
            kind: huge,
            ..SurfaceProfile::default()
        }),
    });
    session.advance_to(T0 + 20 * MS, |_| {});
    let rejections = session.take_rejections();
    assert_eq!(rejections.len(), 1, "{rejections:?}");
    let r = &rejections[0];
    assert!(r.field.contains("kind"), "{}", r.field);
    assert!(
        r.reason.len() <= 400,
        "reason of {} bytes: {}…",
        r.reason.len(),
        &r.reason[..400.min(r.reason.len())]
    );
    assert!(
        !r.reason.contains('\u{1b}'),
        "control character echoed: {}",
        r.reason
    );
    assert!(
        r.reason.contains("bytes)"),
        "the length is not said: {}",
        r.reason
    );
}

/// A ShaftState cut by 1–3 bytes and zero-padded without saying so decodes with the top
/// bytes of torque_nm zero (3.3e-312 N·m in the DDS campaign): rejected, not applied.
#[test]
fn a_speed_or_torque_too_small_to_be_real_is_rejected() {
    let p = ParamSet::nasa_glenn();
    let mut session = Session::new(&p).unwrap();
    let good = 45.2f64.to_le_bytes();
    let mut inputs = vec![shaft(T0, 4000.0, 45.2)];
    for (k, cut) in (1..=3).enumerate() {
        let mut bytes = good;
        bytes[8 - cut..].fill(0);
        let torque = f64::from_le_bytes(bytes);
        assert!(torque != 0.0 && torque.abs() < 1e-300, "{torque:e}");
        inputs.push(shaft(T0 + (k as u64 + 1) * MS, 4000.0, torque));
    }
    inputs.push(shaft(T0 + 5 * MS, 3.3e-312, 45.2));
    inputs.push(shaft(T0 + 6 * MS, 0.0, 0.0)); // zero is a real value
    let _ = run(&mut session, &inputs, &[], T0 + 20 * MS);
    let h = session.health();
    assert_eq!(
        h.rejected.get("shaft_state.torque_nm"),
        Some(&3),
        "{:?}",
        h.rejected
    );
    assert_eq!(
        h.rejected.get("shaft_state.speed_rpm"),
        Some(&1),
        "{:?}",
        h.rejected
    );
    let r = session.take_rejections();
    assert!(r[0].reason.contains("zero-padded"), "{}", r[0].reason);
}

#[path = "session/comparison.rs"]
mod comparison;

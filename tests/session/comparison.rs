//! The live comparison as a session output: independent of how the caller
//! advances, reproduced from a recorded bag, and its sample-rate override counted.

use super::*;

/// The preset comparing `/rig/accel` of `type_name`, field `field`, at a given 51.2 kHz.
fn comparing_with(type_name: &str, field: &str) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in [
        "compare.measured_topic=/rig/accel".to_string(),
        format!("compare.measured_type={type_name}"),
        format!("compare.measured_field={field}"),
        "compare.sample_rate_hz=51200".to_string(),
    ] {
        p.apply_set(&s).unwrap();
    }
    p
}

/// A session comparing with a headerless 51.2 kHz `Float64MultiArray` on `/rig/accel`.
fn comparing() -> ParamSet {
    comparing_with("std_msgs/msg/Float64MultiArray", "data")
}

/// 0.6 s of a steady 4875 rpm, 45.2 N·m ShaftState input (one per ms), and the plain
/// session's outputs of it up to [`END`].
fn steady_run() -> (Vec<Received>, Vec<Emitted>) {
    let shafts: Vec<Received> = (0..600).map(|k| shaft(T0 + k * MS, 4875.0, 45.2)).collect();
    let plain = run(
        &mut Session::new(&ParamSet::nasa_glenn()).unwrap(),
        &shafts,
        &[],
        END,
    );
    (shafts, plain)
}

/// 0.6 s at a steady 4875 rpm, and as measured stream the session's own a_px × 2
/// (+6.02 dB) in blocks received 13 ms (+ 0–4 ms jitter) after their end, an empty one
/// after every 10th; all in receive order, with the plain session's outputs and the
/// number of empty blocks.
fn measured_run() -> (Vec<Received>, Vec<Emitted>, u64) {
    use gearnoise::ros::{to_cdr_payload, Float64MultiArray};
    use gearnoise::session::compare::Measured;
    let (shafts, plain) = steady_run();
    let (mut measured, mut empty) = (Vec::new(), 0);
    let blocks = plain.iter().filter_map(|e| match &e.output {
        Output::Vibration(b) => Some(b),
        _ => None,
    });
    for (k, b) in blocks.enumerate() {
        let at = b.header.stamp.as_nanos() as u64 + 10 * MS + 13 * MS + (k as u64 % 3) * 2 * MS;
        let mut data = vec![b.accel_px.iter().map(|v| 2.0 * v).collect()];
        if k % 10 == 9 {
            data.push(Vec::new());
            empty += 1;
        }
        for data in data {
            let m = Float64MultiArray {
                data,
                ..Float64MultiArray::default()
            };
            let payload = to_cdr_payload(&m).unwrap();
            measured.push(Received {
                receive_ns: at,
                input: Input::Measured(Measured {
                    payload,
                    stamp: None,
                }),
            });
        }
    }
    let mut inputs = [shafts, measured].concat();
    inputs.sort_by_key(|r| r.receive_ns);
    (inputs, plain, empty)
}

/// Where two output sequences first differ (without quoting whole blocks).
fn first_difference(a: &[Emitted], b: &[Emitted]) -> String {
    let kind = |e: Option<&Emitted>| {
        e.map(|e| match &e.output {
            Output::Vibration(_) => format!("vibration at {}", e.at_ns),
            Output::Harmonics(_) => format!("harmonics at {}", e.at_ns),
            Output::Comparison(c) => format!("comparison at {}: {:?}", e.at_ns, c.difference_db),
        })
    };
    let i = (0..a.len().max(b.len())).find(|&i| a.get(i) != b.get(i));
    i.map_or("none".into(), |i| {
        format!(
            "#{i} of {}/{}: {:?} vs {:?}",
            a.len(),
            b.len(),
            kind(a.get(i)),
            kind(b.get(i))
        )
    })
}

/// End of [`measured_run`]: 50 ms after the last input.
const END: u64 = T0 + 650 * MS;

#[test]
fn the_live_comparison_is_a_session_output_that_does_not_depend_on_the_advancing() {
    let (inputs, plain, empty) = measured_run();
    // Past the last measured block.
    let end = END + 50 * MS;
    let p = comparing();
    let fine: Vec<u64> = inputs.iter().map(|r| r.receive_ns - 1).collect();
    let jittery: Vec<u64> = (0..140)
        .map(|k| T0 + k * 5 * MS + (k * 7919 % 4) * MS)
        .collect();
    let mut session = Session::new(&p).unwrap();
    let a = run(&mut session, &inputs, &fine, end);
    let b = run(&mut Session::new(&p).unwrap(), &inputs, &jittery, end);
    let c = run(&mut Session::new(&p).unwrap(), &inputs, &[], end);
    for (other, how) in [(&b, "jittery advancing"), (&c, "advancing once")] {
        assert!(
            a == *other,
            "{how} changed the outputs: {}",
            first_difference(&a, other)
        );
    }
    // The measured stream changes nothing about the prediction.
    let predicted: Vec<&Emitted> = a
        .iter()
        .filter(|e| !matches!(e.output, Output::Comparison(_)))
        .collect();
    assert!(predicted.len() > plain.len());
    assert_eq!(predicted[..plain.len()], plain.iter().collect::<Vec<_>>());
    // Each comparison follows the HarmonicSpl it goes with, with its header; past the
    // first window every one reads the gain at every harmonic.
    let mut compared = 0;
    for w in a.windows(2) {
        let (Output::Harmonics(h), Output::Comparison(c)) = (&w[0].output, &w[1].output) else {
            continue;
        };
        assert_eq!(
            (c.header.clone(), w[1].at_ns),
            (h.header.clone(), w[0].at_ns)
        );
        assert_eq!(c.order.len(), p.int("analysis.harmonics") as usize);
        for d in &c.difference_db {
            assert!(
                (d - 20.0 * 2f64.log10()).abs() < 0.05,
                "{:?}",
                c.difference_db
            );
        }
        compared += 1;
    }
    let comparisons = a
        .iter()
        .filter(|e| matches!(e.output, Output::Comparison(_)))
        .count();
    assert!(
        compared >= 3 && compared == comparisons,
        "{compared} of {comparisons}"
    );
    let m = session
        .health()
        .measured
        .expect("counters of the measured stream");
    assert_eq!(
        (m.messages, m.comparisons),
        (inputs.len() as u64 - 600, compared as u64)
    );
    assert_eq!(m.bad, empty, "{m:?}");
    assert_eq!(m.last_bad.as_deref(), Some("the field holds no samples"));
}

#[test]
fn replaying_a_recorded_comparison_reproduces_its_payloads() {
    use gearnoise::recording::BagReader;
    use gearnoise::session::record::SessionRecorder;
    use gearnoise::session::replay::{feed, replay_bag};
    use gearnoise::session::topics::TopicNames;
    let (inputs, _, _) = measured_run();
    let p = comparing();
    let dir = tempfile::tempdir().unwrap();
    let (bag, again) = (dir.path().join("live"), dir.path().join("again"));
    let names = TopicNames::default();
    let mut rec = SessionRecorder::create(&bag, &p, &names, None).unwrap();
    rec.add_comparison(&names.comparison).unwrap();
    rec.add_measured("/rig/accel", "std_msgs/msg/Float64MultiArray")
        .unwrap();
    let mut live = Vec::new();
    let mut session = Session::new(&p).unwrap();
    feed(
        &mut session,
        inputs.into_iter().map(Ok),
        Some(&mut rec),
        0,
        |e| live.push(e.clone()),
    )
    .unwrap();
    rec.finish().unwrap();
    let mut replayed = Vec::new();
    let report = replay_bag(
        &bag,
        Some(&again),
        &p,
        |e| replayed.push(e.clone()),
        |_, _| {},
    )
    .unwrap();
    assert_eq!(report.measured_topic.as_deref(), Some("/rig/accel"));
    assert!(report.comparisons >= 3, "{report:?}");
    assert_eq!(replayed, live);
    // Both bags hold the same comparison payloads.
    let payloads = |bag: &std::path::Path| -> Vec<Vec<u8>> {
        let r = BagReader::open(bag).unwrap();
        let mut v = Vec::new();
        for m in r.messages() {
            let m = m.unwrap();
            if m.topic.topic == "/gearnoise/harmonic_comparison" {
                v.push(m.data);
            }
        }
        v
    };
    assert_eq!(payloads(&bag).len() as u64, report.comparisons);
    assert_eq!(payloads(&bag), payloads(&again));
}

/// A measured `VibrationBlock` stream whose blocks claim 25.6 kHz while
/// `compare.sample_rate_hz` says 51.2 kHz: the given rate is used (the
/// comparison still reads the +6.02 dB gain) and every such block is counted
/// with both rates, for the node's WARN on `/diagnostics`.
#[test]
fn a_block_rate_the_given_sample_rate_replaces_is_counted() {
    use gearnoise::ros::{to_cdr_payload, VibrationBlock};
    use gearnoise::session::compare::Measured;
    let p = comparing_with("gearnoise_msgs/msg/VibrationBlock", "accel_px");
    let (shafts, plain) = steady_run();
    let measured: Vec<Received> = plain
        .iter()
        .filter_map(|e| match &e.output {
            Output::Vibration(b) => Some(b),
            _ => None,
        })
        .map(|b| {
            let m = VibrationBlock {
                header: b.header.clone(),
                sample_rate_hz: 25_600.0,
                accel_px: b.accel_px.iter().map(|v| 2.0 * v).collect(),
                ..VibrationBlock::default()
            };
            Received {
                receive_ns: b.header.stamp.as_nanos() as u64 + 23 * MS,
                input: Input::Measured(Measured {
                    payload: to_cdr_payload(&m).unwrap(),
                    stamp: Some(b.header.stamp),
                }),
            }
        })
        .collect();
    let blocks = measured.len() as u64;
    let mut inputs = [shafts, measured].concat();
    inputs.sort_by_key(|r| r.receive_ns);
    let mut session = Session::new(&p).unwrap();
    let out = run(&mut session, &inputs, &[], END + 50 * MS);
    let m = session.health().measured.expect("measured counters");
    assert_eq!((m.messages, m.bad), (blocks, 0), "{m:?}");
    assert_eq!(m.replaced_rate_blocks, blocks, "{m:?}");
    assert_eq!(m.last_replaced_rate_hz, Some((25_600.0, 51_200.0)));
    let comparisons: Vec<&Vec<f64>> = out
        .iter()
        .filter_map(|e| match &e.output {
            Output::Comparison(c) => Some(&c.difference_db),
            _ => None,
        })
        .collect();
    assert!(comparisons.len() >= 3, "{}", comparisons.len());
    for d in comparisons.iter().flat_map(|c| c.iter()) {
        assert!((d - 20.0 * 2f64.log10()).abs() < 0.05, "{comparisons:?}");
    }
}

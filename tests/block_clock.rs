//! One block clock (issue 15 item 3): the session's due times and the blocks'
//! stamps are the pipeline's integer-ns block grid, however long the run and
//! whatever gap the input had.

use gearnoise::config::ParamSet;
use gearnoise::ros::{Header, ShaftState, Time};
use gearnoise::session::{Emitted, Input, Output, Received, Session};

/// A stamp with a part below the second and below the µs, so nothing lands on
/// round numbers by luck.
const T0: u64 = 1_800_000_000_123_456_789;
const MS: u64 = 1_000_000;

fn shaft(t_ns: u64, speed_rpm: f64) -> Received {
    Received {
        receive_ns: t_ns,
        input: Input::Shaft(ShaftState {
            header: Header::new(Time::from_nanos(t_ns as i64), "pinion"),
            speed_rpm,
            torque_nm: 22.6,
        }),
    }
}

/// Runs `inputs` through a session of `params`, advancing to each input's receive
/// time and finally to `end`; returns (stamp, due time) of every VibrationBlock.
fn block_times(params: &ParamSet, inputs: &[Received], end: u64) -> Vec<(u64, u64)> {
    let mut session = Session::new(params).unwrap();
    let mut out: Vec<Emitted> = Vec::new();
    for r in inputs {
        session.advance_to(r.receive_ns, |e| out.push(e));
        session.receive(r.clone());
    }
    session.advance_to(end, |e| out.push(e));
    out.iter()
        .filter_map(|e| match &e.output {
            Output::Vibration(v) => Some((v.header.stamp.as_nanos() as u64, e.at_ns)),
            _ => None,
        })
        .collect()
}

/// Checks that every block starts on `origin + round(k·N·10⁹/f_s)` and is due
/// exactly when the next block starts.
/// (Integer arithmetic: f64 cannot hold 10 years in ns to the ns.)
fn assert_on_grid(times: &[(u64, u64)], origin: u64, samples: u128, rate_hz: u128) {
    assert!(!times.is_empty());
    for &(stamp, due) in times {
        let k = ((stamp - origin) as f64 * rate_hz as f64 / (samples as f64 * 1e9)).round() as u128;
        let on_grid =
            |k: u128| origin + ((2 * k * samples * 1_000_000_000 + rate_hz) / (2 * rate_hz)) as u64;
        assert_eq!(stamp, on_grid(k), "block {k} starts off the grid");
        assert_eq!(due, on_grid(k + 1), "block {k} is due off the grid");
    }
}

#[test]
fn blocks_stay_on_the_integer_grid_after_a_ten_year_gap() {
    let p = ParamSet::nasa_glenn();
    let years = 10 * 365 * 86_400_000 * MS;
    let mut inputs: Vec<Received> = (0..50).map(|k| shaft(T0 + k * MS, 3000.0)).collect();
    inputs.extend((0..50).map(|k| shaft(T0 + years + k * MS, 3000.0)));
    let times = block_times(&p, &inputs, T0 + years + 60 * MS);
    let after: Vec<_> = times.iter().copied().filter(|t| t.0 > T0 + years).collect();
    assert!(after.len() >= 4, "blocks after the gap: {times:?}");
    // 512 samples at 51.2 kHz: exactly 10 ms.
    assert_on_grid(&times, T0, 512, 51_200);
}

#[test]
fn a_block_that_is_not_a_whole_number_of_ns_is_rounded_block_by_block() {
    let mut p = ParamSet::nasa_glenn();
    // 7 samples at 3 kHz: 2 333 333.3 ns per block.
    p.apply_set("node.sample_rate_hz=3000.0").unwrap();
    p.apply_set("node.block_duration_ms=2.3333333").unwrap();
    let day = 86_400_000 * MS;
    let mut inputs: Vec<Received> = (0..30).map(|k| shaft(T0 + k * MS, 3000.0)).collect();
    inputs.extend((0..30).map(|k| shaft(T0 + 40 * day + k * MS, 3000.0)));
    let times = block_times(&p, &inputs, T0 + 40 * day + 40 * MS);
    assert!(times.iter().any(|t| t.0 > T0 + 40 * day));
    assert_on_grid(&times, T0, 7, 3000);
}

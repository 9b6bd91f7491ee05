//! The time base over a full hour at 51.2 kHz with 2026 epoch stamps (issue
//! 14 item 2), through the functions `compare` and the node's live
//! comparison use: every block start and every sample index exact, for
//! stamped blocks, headerless blocks with receive jitter, dropped blocks and
//! a publisher restart (offline placement), and the live count. A full
//! `compare` of an hour is too heavy for CI (see the report of issue 14: its
//! memory grows with the samples held); known_answers.rs runs the full
//! comparison on 60 s.

use gearnoise::compare::blocks::{place, BlockCount, Received};
use gearnoise::compare::signal::sample_index;

use super::known::EPOCH_2026;

const FS: f64 = 51_200.0;
const HOUR_S: u64 = 3600;

/// Start of sample `n` of a stream whose sample 0 is at `epoch` ns, in
/// integer arithmetic (rounded half up): the truth, independent of f64.
fn exact_ns(epoch: i64, n: u64) -> i64 {
    let (num, den) = (2 * n as i128 * 1_000_000_000, 2 * FS as i128);
    epoch + ((num + den / 2) / den) as i64
}

/// A deterministic latency in [0, 0.3 block) for block `k` (every 4th on time), ns.
fn latency(k: u64, block_ns: i64) -> i64 {
    if k.is_multiple_of(4) {
        return 0;
    }
    let h = k.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 11;
    (h as f64 / (1u64 << 53) as f64 * 0.3 * block_ns as f64) as i64
}

#[test]
fn every_block_start_and_sample_index_is_exact_over_an_hour() {
    let epoch = EPOCH_2026 + 123_456_789;
    // 512 samples: 10 ms blocks; 333: 6,503,906.25 ns, not a whole ns.
    for samples in [512u64, 333] {
        let blocks = HOUR_S * FS as u64 / samples;
        let block_ns = exact_ns(0, samples);
        // Stamped blocks (header.stamp of the first sample).
        for k in 0..blocks {
            let stamp = exact_ns(epoch, k * samples);
            assert_eq!(
                sample_index(stamp, epoch, FS),
                (k * samples) as f64,
                "{samples}-sample block {k} at its stamp"
            );
        }
        // Headerless: received when the last sample is in, plus a latency;
        // three blocks lost, and a 40-block pause of the publisher.
        let dropped = [1000, 1001, blocks / 2];
        let pause = (blocks * 5 / 6)..(blocks * 5 / 6 + 40);
        let kept: Vec<u64> = (0..blocks)
            .filter(|k| !dropped.contains(k) && !pause.contains(k))
            .collect();
        let received: Vec<Received> = kept
            .iter()
            .map(|&k| Received {
                received_ns: exact_ns(epoch, (k + 1) * samples) + latency(k, block_ns),
                samples: samples as usize,
                fs: FS,
            })
            .collect();
        let placed = place(&received);
        assert_eq!(placed.lost_blocks, 3, "{samples}");
        assert_eq!(placed.restarts, 1, "{samples}");
        for (&k, &start) in kept.iter().zip(&placed.starts) {
            assert_eq!(start, exact_ns(epoch, k * samples), "{samples}: block {k}");
            assert_eq!(
                sample_index(start, placed.starts[0], FS),
                (k * samples) as f64,
                "{samples}: sample index of block {k}"
            );
        }
        // The node's live count, which cannot look ahead: exact over the
        // undisturbed hour.
        let mut count = BlockCount::default();
        for k in 0..blocks {
            let at = exact_ns(epoch, (k + 1) * samples) + latency(k, block_ns);
            let start = count.start(at, samples as usize, FS);
            assert_eq!(
                start,
                exact_ns(epoch, k * samples),
                "{samples}: live block {k}"
            );
        }
    }
}

/// The same hour counted the way issue 14 found it (block starts summed in
/// f64 seconds of Unix time) does slip: the data above can catch the defect.
#[test]
fn the_hour_catches_f64_unix_seconds() {
    let epoch = EPOCH_2026 + 123_456_789;
    let samples = 512u64;
    let (mut t, t0) = (epoch as f64 * 1e-9, epoch as f64 * 1e-9);
    let mut slips = 0;
    for k in 0..HOUR_S * FS as u64 / samples {
        if ((t - t0) * FS).round() != (k * samples) as f64 {
            slips += 1;
        }
        t += samples as f64 / FS;
    }
    assert!(slips > 0, "f64 Unix seconds stayed exact");
}

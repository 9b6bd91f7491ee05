//! `gearnoise bench --compare-seconds S`: `compare` end to end (bag read,
//! decoding, delay, order analysis, report) on a synthetic S-second run.

use super::bench::{cpu_note, Clock};
use crate::synthetic;

/// Writes the synthetic bag to a temporary folder, times the comparison of it.
pub fn bench_compare(seconds: f64, fs: f64) -> anyhow::Result<()> {
    let dir = std::env::temp_dir().join(format!("gearnoise-bench-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let options = synthetic::bench_bag(&dir, seconds, fs)?;
    let clock = Clock::start();
    let report = crate::compare::compare(&dir, &options);
    let (wall, cpu) = clock.elapsed();
    let _ = std::fs::remove_dir_all(&dir);
    let report = report?;
    println!(
        "compare of {seconds} s at {fs} Hz (two streams, {} windows): {wall:.3} s wall{}",
        report.windows,
        cpu_note(cpu, 1.0, "s")
    );
    println!(
        "  delay {:.2} samples, H1 difference {:+.3} dB (expected {:+.3})",
        report.alignment.delay_samples,
        report.harmonics[0].levels.difference_db,
        20.0 * 1.1f64.log10()
    );
    Ok(())
}

//! `gearnoise replay`, `recover` and `reindex`: offline work on recorded bags.

use std::path::PathBuf;

use clap::Args;

use super::progress::Progress;
use super::RecordedConfigArgs;
use crate::recording::{recover, reindex, Damage};
use crate::tables::{check_destination, write_parquet};
use gearnoise_commands::replay as commands;

#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// Recorded bag: a bag directory or a single .mcap file.
    input: PathBuf,
    /// New bag directory for the inputs and the fresh outputs (must not exist; removed again if the replay fails).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    #[command(flatten)]
    config: RecordedConfigArgs,
    /// Also write the harmonic reports to FILE as Apache Parquet, one row per
    /// report and harmonic (docs/parquet.md).
    #[arg(long, value_name = "FILE")]
    parquet: Option<PathBuf>,
    /// Also serve every topic to Foxglove, paced to the recording's log times
    /// (real time, or --rate) instead of as fast as possible (docs/live-view.md).
    #[command(flatten)]
    live: super::live::LiveArgs,
    /// With --live: playback speed (2 = twice as fast), in [0.001, 1000].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    rate: f64,
    /// With --live: wait up to this long for a first viewer's subscriptions, s.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    wait: f64,
}

/// Sleeps until log time `log_ns` is due at `rate` from the first one seen.
fn pacer(rate: f64) -> impl FnMut(u64) {
    let mut origin: Option<(u64, std::time::Instant)> = None;
    move |log_ns| {
        let (first, start) = *origin.get_or_insert((log_ns, std::time::Instant::now()));
        let due =
            std::time::Duration::from_secs_f64(log_ns.saturating_sub(first) as f64 * 1e-9 / rate);
        if let Some(wait) = due.checked_sub(start.elapsed()) {
            std::thread::sleep(wait);
        }
    }
}

pub fn replay(args: &ReplayArgs) -> anyhow::Result<()> {
    crate::Error::check_in_range("--rate", args.rate, crate::ros::node::play::RATE_RANGE)?;
    crate::Error::check_in_range("--wait", args.wait, crate::ros::node::play::WAIT_RANGE)?;
    // The live view's settings from the preset and --set over it (the recorded set
    // is the replay's model, not where it is shown).
    let view = super::live::start(&args.live.settings(&args.config.config.load()?)?)?;
    let mut pace = pacer(args.rate);
    let live = view.as_ref().map(|v| crate::session::replay::LiveReplay {
        tap: v.tap(),
        wait: std::time::Duration::from_secs_f64(args.wait),
        pace: &mut pace,
    });
    let mut progress = None::<Progress>;
    let run = super::warned(|w| {
        commands::run_to(
            &args.input,
            commands::Targets {
                out: Some(&args.out),
                live,
            },
            &args.config.sources(),
            args.parquet.is_some(),
            w,
            || match &args.parquet {
                Some(path) => Ok(check_destination("--parquet", path)?),
                None => Ok(()),
            },
            |done, total| {
                progress
                    .get_or_insert_with(|| Progress::new(total as usize, "messages"))
                    .update(done as usize)
            },
        )
    })?;
    if let Some(p) = progress {
        p.finish();
    }
    super::live::finish(view);
    let report = &run.report;
    println!(
        "replayed {} input messages over {:.2} s of recording in {:.2} s ({:.0}× real time): \
         {} vibration blocks, {} harmonic reports",
        run.inputs(),
        report.seconds,
        run.wall_s,
        report.seconds / run.wall_s.max(1e-9),
        report.blocks,
        report.harmonics
    );
    println!("parameters: {}", run.parameters);
    for line in commands::notes(&run) {
        println!("{line}");
    }
    if let Some(bag) = &report.bag {
        println!(
            "bag: {} ({} messages)",
            bag.dir.display(),
            bag.metadata.message_count
        );
    }
    if let (Some(path), Some(table)) = (&args.parquet, &run.table) {
        write_parquet("--parquet", path, table)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Where a replay's parameters came from, in the order applied: the recorded
/// set (or the preset), then each --config file and each --set.
pub(super) fn parameter_sources(
    config: &RecordedConfigArgs,
    recorded: Option<crate::session::recorded_params::RecordSource>,
) -> String {
    config.sources().describe(recorded)
}

#[derive(Debug, Args)]
pub struct RecoverArgs {
    /// Damaged bag: a bag directory or a single .mcap file.
    input: PathBuf,
    /// New bag directory for what can be salvaged (must not exist).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
}

/// "1 topic", "3 topics".
fn counted(n: u64, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

fn print_damage(damage: &[Damage]) {
    for d in damage {
        match d.offset {
            Some(o) => println!("lost: {} at offset {o}: {}", d.path.display(), d.reason),
            None => println!("lost: {}: {}", d.path.display(), d.reason),
        }
    }
}

pub fn recover_bag(args: &RecoverArgs) -> anyhow::Result<()> {
    let report = recover(&args.input, &args.out)?;
    if report.messages == 0 {
        // An empty bag would look like a salvage: remove it and say why.
        let _ = std::fs::remove_dir_all(&report.output);
        let why = report.damage.first().map_or(String::new(), |d| {
            format!(
                " (first problem: {})",
                crate::snippet::snippet(&d.reason, 200)
            )
        });
        return Err(crate::recording::RecordingError::new(
            &args.input,
            None,
            format!("nothing salvageable: no complete message{why}"),
        )
        .into());
    }
    println!(
        "recovered {} on {} into {}",
        counted(report.messages as u64, "message"),
        counted(report.topics as u64, "topic"),
        report.output.display()
    );
    print_damage(&report.damage);
    Ok(())
}

#[derive(Debug, Args)]
pub struct ReindexArgs {
    /// Bag directory whose metadata.yaml is to be regenerated from its .mcap files.
    dir: PathBuf,
}

pub fn reindex_bag(args: &ReindexArgs) -> anyhow::Result<()> {
    let (meta, damage) = reindex(&args.dir)?;
    println!(
        "wrote {} ({}, {})",
        args.dir.join(crate::recording::METADATA_FILE).display(),
        counted(meta.message_count, "message"),
        counted(meta.topics_with_message_count.len() as u64, "topic")
    );
    print_damage(&damage);
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn counts_are_singular_for_one() {
        assert_eq!(super::counted(1, "topic"), "1 topic");
        assert_eq!(super::counted(0, "topic"), "0 topics");
        assert_eq!(super::counted(3, "message"), "3 messages");
    }
}

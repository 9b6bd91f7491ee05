//! `gearnoise demo`: the built-in run-up through the node's pipeline.

use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use clap::Args;

use super::ConfigArgs;
use crate::demo::{rig_inputs, run_demo_until, DemoRun, RunUp, DEMO_EPOCH_NS};
use crate::plots::{LineChart, Marker, Series, Style};
use crate::ros::node::outputs::OutputPublisher;
use crate::ros::node::DdsEnv;
use crate::session::record::SessionRecorder;
use crate::session::topics::TopicNames;

#[derive(Debug, Args)]
pub struct DemoArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Length of the simulated run-up, s.
    #[arg(long, default_value_t = 12.0, allow_negative_numbers = true)]
    seconds: f64,
    /// Bag directory to record to, which must not exist yet (default:
    /// bags/demo-<UTC timestamp>); the plots go to its `plots/` folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Record only the rig's input messages, without running the model (how
    /// the `bags/runup` fixture is made).
    #[arg(long)]
    inputs_only: bool,
    /// Also publish the outputs on DDS, paced to real time, as the node would
    /// (domain and interfaces from ROS_DOMAIN_ID / ROS_LOCALHOST_ONLY /
    /// ROS_AUTOMATIC_DISCOVERY_RANGE; run it in a network namespace or with
    /// ROS_LOCALHOST_ONLY=1).
    #[arg(long)]
    dds: bool,
    /// With --dds: wait up to this long for a subscriber before starting; with
    /// --live: for a first viewer's subscriptions, s.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    wait: f64,
    /// Also serve every topic to Foxglove, paced to real time (docs/live-view.md).
    #[command(flatten)]
    live: super::live::LiveArgs,
}

fn timestamp() -> String {
    // Only names the output folder; the model never reads the clock.
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    let (y, m, d) = civil_from_days(days as i64);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Gregorian date of a day count since 1970-01-01 (H. Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

pub fn run(args: &DemoArgs) -> anyhow::Result<()> {
    let params = args.config.load()?;
    if !(args.seconds.is_finite() && args.seconds > 0.0 && args.seconds <= 3600.0) {
        return Err(crate::Error::invalid(
            "--seconds",
            crate::error::compact(args.seconds),
            "a duration in (0, 3600] s",
        )
        .into());
    }
    crate::Error::check_in_range("--wait", args.wait, crate::ros::node::play::WAIT_RANGE)?;
    // Before any directory is made: a port taken or an address not here fails first.
    let view = super::live::start(&args.live.settings(&params)?)?;
    let rig = RunUp {
        duration_s: args.seconds,
        profile_change_s: args.seconds / 2.0,
        ..RunUp::default()
    };
    let out = match &args.out {
        Some(out) => {
            if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent)
                    .map_err(|e| crate::Error::file("--out", parent.display().to_string(), e))?;
            }
            out.clone()
        }
        None => new_demo_dir(&timestamp())?,
    };
    let tap = view.as_ref().map(|v| v.tap());
    let mut recorder =
        SessionRecorder::open(Some(&out), tap, &params, &TopicNames::default(), None)?;
    if args.inputs_only {
        for r in rig_inputs(&rig) {
            recorder.input(&r)?;
        }
        let bag = recorder.finish()?;
        super::live::finish(view);
        println!(
            "bag: {} ({} input messages, no outputs)",
            bag.dir.display(),
            bag.metadata.message_count
        );
        return Ok(());
    }
    let mut dds = if args.dds {
        let p = OutputPublisher::new(
            DdsEnv::from_env()?,
            "gearnoise_demo",
            &TopicNames::default(),
        )?;
        if !p.wait_for_subscriber(Duration::from_secs_f64(args.wait)) {
            println!("no DDS subscriber after {} s: publishing anyway", args.wait);
        }
        Some(p)
    } else {
        None
    };
    super::live::wait_for_viewer(view.as_ref(), args.wait);
    let paced = dds.is_some() || view.is_some();
    // SIGINT or SIGTERM end the run early with a finished bag, as the node does.
    let stop = super::node::stop_flag()?;
    let stopped = || stop.load(std::sync::atomic::Ordering::Relaxed);
    let start = Instant::now();
    let run = run_demo_until(&params, &rig, Some(&mut recorder), stopped, |e| {
        if paced {
            // Real time: an output goes out when its block ends on the rig's clock.
            let due = Duration::from_nanos(e.at_ns.saturating_sub(DEMO_EPOCH_NS));
            if let Some(wait) = due.checked_sub(start.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        if let Some(p) = dds.as_mut() {
            p.publish(e);
        }
    })?;
    if let Some(p) = dds.take() {
        println!("published on DDS ({} refused by full writers)", p.failures);
    }
    let wall = start.elapsed().as_secs_f64();
    let bag = recorder.finish()?;
    super::live::finish(view);
    if stopped() {
        println!(
            "interrupted after {:.1} s of wall time: bag {} finished ({} messages), no summary or plots",
            wall,
            bag.dir.display(),
            bag.metadata.message_count
        );
        return Ok(());
    }
    print!("{}", summary(&rig, &run));
    println!(
        "simulated {:.1} s in {:.1} s ({} vibration blocks, {} harmonic reports)",
        run.seconds,
        wall,
        run.blocks,
        run.reports.len()
    );
    println!(
        "bag: {} ({} messages)",
        bag.dir.display(),
        bag.metadata.message_count
    );
    for path in plots(&run, &rig, &out.join("plots"))? {
        println!("plot: {}", path.display());
    }
    Ok(())
}

/// A level as published (−∞ dB = no transfer function there) as an option.
fn level(db: f64) -> Option<f64> {
    db.is_finite().then_some(db)
}

fn summary(rig: &RunUp, run: &DemoRun) -> String {
    let mut s = format!(
        "gearnoise demo: run-up {:.0} → {:.0} rpm over {:.1} s, torque steps {:?} N·m, \
         pinion undulation (1 µm, mesh harmonic 2) from {:.1} s\n",
        rig.start_rpm, rig.end_rpm, rig.duration_s, rig.torque_steps_nm, rig.profile_change_s
    );
    for (step, torque) in rig.torque_steps_nm.iter().enumerate() {
        let Some((_, last)) = run.reports.iter().rev().find(|(k, _)| *k == step) else {
            let span = rig.duration_s / rig.torque_steps_nm.len() as f64;
            s.push_str(&format!(
                "\nload step {}: {torque} N·m: no harmonic report: the step's {span:.2} s are \
                 shorter than one order-tracking window (node.order_revolutions revolutions, \
                 plus its start-up)\n",
                step + 1
            ));
            continue;
        };
        s.push_str(&format!(
            "\nload step {}: {torque} N·m, last report of the step: mean {:.0} rpm (f_m {:.0} Hz) over its {} revolutions\n",
            step + 1,
            last.speed_rpm,
            last.mesh_frequency_hz,
            last.revolutions
        ));
        s.push_str("  n   f [Hz]   L_px [dB]  L_py [dB]   range [dB]     max L_px over the step\n");
        for (i, h) in last.harmonics.iter().enumerate() {
            let peak = run
                .reports
                .iter()
                .filter(|(k, _)| *k == step)
                .filter_map(|(_, r)| level(r.harmonics.get(i)?.spl_px_db))
                .fold(f64::NEG_INFINITY, f64::max);
            match level(h.spl_px_db) {
                Some(x) => s.push_str(&format!(
                    "{:>3} {:>8.0} {:>10.2} {:>10.2} {:>7.2}-{:<7.2} {:>10.2}\n",
                    h.order, h.frequency_hz, x, h.spl_py_db, h.spl_min_db, h.spl_max_db, peak
                )),
                None => s.push_str(&format!(
                    "{:>3} {:>8.0}   (no transfer function here)\n",
                    h.order, h.frequency_hz
                )),
            }
        }
    }
    s.push_str(
        "\nlevels in dB re 20 µPa at the casing (docs/model.md §9); range: \
         10·log10(|p_x² ∓ p_y²|/p_ref²) with rms pressures, the thesis's range of the total \
         level: the difference to the sum of the x and y paths' mean squares (docs/model.md §9), \
         not the coherent 20·log10(|p_x ∓ p_y|/p_ref)\n",
    );
    s
}

/// Whether a report's order-tracking window straddles a torque step: its
/// start (stamp − revolutions at its mean speed) is in another step than its end.
fn mixed_torque(rig: &RunUp, report: &crate::messages::types::HarmonicSpl) -> bool {
    let end = (report.header.stamp.as_nanos() as u64).saturating_sub(DEMO_EPOCH_NS) as f64 * 1e-9;
    let length = f64::from(report.revolutions) * 60.0 / report.speed_rpm.max(1e-9);
    rig.step_at(end - length) != rig.step_at(end)
}

/// SPL per harmonic vs rpm (`spl_l_px_vs_rpm`, `spl_l_py_vs_rpm`) with the rig's
/// events marked; windows that straddle a torque step are left out of the
/// lines and drawn as grey circles.
fn plots(run: &DemoRun, rig: &RunUp, out: &std::path::Path) -> anyhow::Result<Vec<PathBuf>> {
    let harmonics = run.reports.first().map_or(0, |(_, r)| r.harmonics.len());
    let speed = crate::config::registry::axis_label("operating.speed_rpm");
    let mut written = Vec::new();
    for (axis, name) in [(0, "L_px"), (1, "L_py")] {
        // The windows of one kind; the others are gaps (NaN breaks a line).
        let points = |i: usize, mixed: bool| -> Vec<(f64, f64)> {
            run.reports
                .iter()
                .filter_map(|(_, r)| {
                    let h = r.harmonics.get(i)?;
                    let db = level(if axis == 0 { h.spl_px_db } else { h.spl_py_db })?;
                    let keep = mixed_torque(rig, r) == mixed;
                    Some((r.speed_rpm, if keep { db } else { f64::NAN }))
                })
                .collect()
        };
        let mut chart = LineChart::new(
            &format!("Demo run-up: {name} per mesh harmonic"),
            &speed,
            &format!("{name} [dB re 20 µPa]"),
        );
        for i in 0..harmonics {
            chart = chart.line(
                Series::new(format!("harmonic {}", i + 1), points(i, false)),
                Style::solid(i),
            );
        }
        let mixed: Vec<(f64, f64)> = (0..harmonics).flat_map(|i| points(i, true)).collect();
        if !mixed.is_empty() {
            chart = chart.points(Series::new("window spans a torque step", mixed), None);
        }
        written.extend(
            chart
                .markers(&rig_events(rig))
                .x_from(rig.start_rpm)
                .render(out.join(format!("spl_{}_vs_rpm", name.to_lowercase())))?,
        );
    }
    Ok(written)
}

/// A new, empty `bags/demo-<stamp>` (then `-2`, `-3`, … when a demo started in
/// the same second has it), created here so that two demos never share one.
fn new_demo_dir(stamp: &str) -> anyhow::Result<PathBuf> {
    let bags = PathBuf::from("bags");
    std::fs::create_dir_all(&bags).map_err(|e| crate::Error::file("--out", "bags", e))?;
    for n in 1..1000 {
        let dir = match n {
            1 => bags.join(format!("demo-{stamp}")),
            _ => bags.join(format!("demo-{stamp}-{n}")),
        };
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(crate::Error::file("--out", dir.display().to_string(), e).into()),
        }
    }
    Err(crate::recording::RecordingError::new(
        &bags,
        None,
        format!("999 demo bags of {stamp} exist already; name one with --out"),
    )
    .into())
}

/// The rig's events on the rpm axis: each torque step (the first at the
/// start) and the surface change with what it changed, so that their jumps in
/// the levels are not read as resonances.
fn rig_events(rig: &RunUp) -> Vec<Marker> {
    let steps = rig.torque_steps_nm.len();
    let mut events: Vec<Marker> = (0..steps)
        .map(|k| {
            let t = rig.duration_s * k as f64 / steps as f64;
            Marker {
                x: rig.drive_at(t).0,
                label: format!("{} N·m", rig.torque_steps_nm[k]),
            }
        })
        .collect();
    let p = rig.changed_profile(Default::default());
    events.push(Marker {
        x: rig.drive_at(rig.profile_change_s).0,
        label: format!(
            "pinion undulation {} µm at harmonic {}",
            p.amplitude_um, p.harmonic
        ),
    });
    events.sort_by(|a, b| a.x.total_cmp(&b.x));
    events
}

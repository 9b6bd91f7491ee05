//! `gearnoise node`, `gearnoise play` and the hidden test peer `gearnoise probe`: thin
//! shells over [`crate::ros::node`] (the crate `gearnoise-node`) and the test-support
//! crate `gearnoise-probe`.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use clap::Args;

use super::ConfigArgs;
use crate::ros::node::play::{play, PlayOptions};
use crate::ros::node::{live, DdsEnv, RosArgs};
use crate::session::topics::TopicNames;
use gearnoise_probe::{self as probe, ProbeOptions};

#[derive(Debug, Args)]
pub struct NodeArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Record every input and output to this bag directory (sets `record.dir`).
    #[arg(long, value_name = "DIR")]
    record: Option<PathBuf>,
    /// Also serve every topic the node records to Foxglove (docs/live-view.md).
    #[command(flatten)]
    live: super::live::LiveArgs,
}

#[derive(Debug, Args)]
pub struct PlayArgs {
    /// Bag directory or .mcap file.
    input: PathBuf,
    /// Playback speed (2 = twice as fast), in [0.001, 1000].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    rate: f64,
    /// Publish /clock (rosgraph_msgs/msg/Clock) and keep the recorded stamps.
    #[arg(long)]
    clock: bool,
    /// Wait up to this long for subscribers (and with --live a first viewer) before
    /// playing, s, in [0, 600].
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    wait: f64,
    /// Also serve the played messages to Foxglove (docs/live-view.md).
    #[command(flatten)]
    live: super::live::LiveArgs,
}

#[derive(Debug, Args)]
pub struct ProbeArgs {
    #[arg(long, default_value_t = 0.0)]
    publish: f64,
    /// Publish exactly this many messages at --rate (instead of for --publish seconds),
    /// however long that takes.
    #[arg(long)]
    count: Option<u64>,
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    #[arg(long, default_value_t = 4875.0)]
    speed: f64,
    #[arg(long)]
    ramp_to: Option<f64>,
    #[arg(long, default_value_t = 45.2)]
    torque: f64,
    #[arg(long)]
    joint: Option<String>,
    #[arg(long)]
    bad: bool,
    #[arg(long)]
    profile_harmonic: Option<u32>,
    #[arg(long, default_value_t = 0.0)]
    listen: f64,
    #[arg(long, default_value_t = 0)]
    latency: usize,
    #[arg(long = "set-param")]
    set_param: Vec<String>,
    #[arg(long, default_value = "/gearnoise")]
    node: String,
    #[arg(long)]
    watch_pid: Option<u32>,
    /// Topic of ShaftState (default /drive/shaft_state).
    #[arg(long)]
    shaft_topic: Option<String>,
    /// Republish the node's accel_px × --echo-gain as Float64MultiArray on this topic.
    #[arg(long)]
    echo: Option<String>,
    #[arg(long, default_value_t = 1.0)]
    echo_gain: f64,
    /// With --echo: every 10th block is followed by an empty (bad) one.
    #[arg(long)]
    echo_bad: bool,
}

/// SIGINT and SIGTERM set the returned flag (the node and the demo finish
/// their bag on it).
pub(super) fn stop_flag() -> anyhow::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, Arc::clone(&stop))
            .map_err(|e| gearnoise_node::NodeError::dds("installing the signal handler", e))?;
    }
    Ok(stop)
}

pub fn run_node(args: &NodeArgs, ros: &RosArgs) -> anyhow::Result<()> {
    let mut params = args.config.load()?;
    ros.apply_params(&mut params)?;
    if let Some(dir) = &args.record {
        params.apply_set(&format!(
            "record.dir={}",
            crate::config::Value::Word(dir.display().to_string()).to_yaml_flow()
        ))?;
    }
    let env = DdsEnv::from_env()?;
    let view = super::live::start(&args.live.settings(&params)?)?;
    let tap = view.as_ref().map(|v| v.tap());
    let s = live::run(params, ros, env, stop_flag()?, tap);
    super::live::finish(view);
    let s = s?;
    eprintln!(
        "gearnoise node: stopped after {} blocks; {} inputs received, {} outputs published ({} failed)",
        s.blocks, s.received, s.published, s.publish_failures
    );
    if let Some(r) = s.recording {
        eprintln!(
            "recording: {} ({} messages)",
            r.dir.display(),
            r.metadata.message_count
        );
    }
    Ok(())
}

pub fn run_play(args: &PlayArgs) -> anyhow::Result<()> {
    let opts = PlayOptions {
        rate: args.rate,
        clock: args.clock,
        wait_s: args.wait,
        clock_topic: TopicNames::default().clock,
    };
    let live = args.live.settings(&crate::config::ParamSet::nasa_glenn())?;
    let view = super::live::start(&live)?;
    let tap = view.as_ref().map(|v| v.tap());
    let s = play(&args.input, &opts, DdsEnv::from_env()?, stop_flag()?, tap);
    super::live::finish(view);
    let s = s?;
    for (topic, n) in &s.published {
        println!("{topic}: {n} messages");
    }
    println!("played {:.3} s of recorded time", s.recorded_s);
    for topic in &s.unheard {
        let n = s.published.get(topic).copied().unwrap_or(0);
        eprintln!(
            "gearnoise play: warning: nobody subscribed to {topic} (waited {} s): its {n} messages went nowhere",
            args.wait
        );
    }
    Ok(())
}

pub fn run_probe(a: &ProbeArgs) -> anyhow::Result<()> {
    let mut names = TopicNames::default();
    if let Some(t) = &a.shaft_topic {
        names.shaft_state = t.clone();
    }
    let o = ProbeOptions {
        publish_s: a.publish,
        count: a.count,
        rate_hz: a.rate,
        speed_rpm: a.speed,
        ramp_to_rpm: a.ramp_to,
        torque_nm: a.torque,
        joint: a.joint.clone(),
        bad: a.bad,
        profile_harmonic: a.profile_harmonic,
        listen_s: a.listen,
        latency_steps: a.latency,
        set_params: a.set_param.clone(),
        set_node: a.node.clone(),
        watch_pid: a.watch_pid,
        echo: a.echo.clone().map(|t| (t, a.echo_gain)),
        echo_bad: a.echo_bad,
        names,
    };
    Ok(probe::run(&o, DdsEnv::from_env()?, stop_flag()?)?)
}

//! A test and benchmark peer of the node (`gearnoise probe`, hidden): publishes shaft
//! states (steady, ramped, as JointState, with bad messages mixed in), listens to the
//! outputs and prints one JSON line per received message, measures input→output latency,
//! sets parameters through the node's parameter services, and republishes the node's own
//! prediction scaled by a gain as a "measured" stream for the live comparison.
//!
//! Test support, not product: the node tests (`tests/node/`) and the latency and soak
//! benchmarks drive the node with it. It stands on `gearnoise-node` (the same topic
//! table, QoS and discovery wait as the node) and the application only wires the hidden
//! subcommand to [`run`].
#![forbid(unsafe_code)]

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::{Context, Node, NodeName, NodeOptions, Publisher};
use serde_json::json;

use gearnoise_messages::{Header, JointState, ShaftState, SurfaceProfile, Time};
use gearnoise_node::error::{NodeError, Result};
use gearnoise_node::topics::{advertise, wait_for_discovery, wall_ns, SpinnerThread};
use gearnoise_node::DdsEnv;
use gearnoise_session::session::topics::{self as table, TopicNames};

mod listen;
mod set_params;

use listen::{Echo, Latency, Outputs};
use set_params::ParamClient;

/// What the probe does.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeOptions {
    /// Publish for this long, s (0 = do not publish).
    pub publish_s: f64,
    /// Publish exactly this many messages instead (however long that takes at `rate_hz`).
    pub count: Option<u64>,
    /// Publish rate, Hz.
    pub rate_hz: f64,
    /// Speed at the start and the end of the publishing, rpm (linear in between).
    pub speed_rpm: f64,
    pub ramp_to_rpm: Option<f64>,
    /// Torque, N·m.
    pub torque_nm: f64,
    /// Publish `sensor_msgs/JointState` of this joint instead of ShaftState.
    pub joint: Option<String>,
    /// Every 5th message is bad (cycling NaN speed, negative speed, torque over the
    /// maximum, a stamp 100 s off), plus one SurfaceProfile with wrong array lengths.
    pub bad: bool,
    /// Publish a valid sinusoidal pinion profile of this mesh harmonic (1 µm) before
    /// waiting for the node (transient local: a node started later still gets it).
    pub profile_harmonic: Option<u32>,
    /// Listen to vibration, harmonics, diagnostics and /rosout for this long, s (0 = do not).
    pub listen_s: f64,
    /// Latency benchmark: this many speed steps (0 = none).
    pub latency_steps: usize,
    /// Set these parameters (`name=value`) on node `set_node` (fully qualified).
    pub set_params: Vec<String>,
    pub set_node: String,
    /// Republish each received VibrationBlock's `accel_px` × `gain` as
    /// `std_msgs/Float64MultiArray` on this topic (a "measured" stream with a known answer);
    /// with `echo_bad`, every 10th block is followed by an empty one (a bad measured message).
    pub echo: Option<(String, f64)>,
    pub echo_bad: bool,
    /// Sample the RSS of this process id every second while running.
    pub watch_pid: Option<u32>,
    /// Topic names.
    pub names: TopicNames,
}

impl ProbeOptions {
    /// Whether it publishes speed inputs (for a time or a count).
    fn publishes(&self) -> bool {
        self.publish_s > 0.0 || self.count.is_some_and(|n| n > 0)
    }
}

/// Prints one JSON line on stdout.
fn line(v: serde_json::Value) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{v}");
    let _ = out.flush();
}

fn rss_kib(pid: u32) -> Option<u64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let l = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    l.split_whitespace().nth(1)?.parse().ok()
}

/// Runs the probe; output goes to stdout as JSON lines.
pub fn run(o: &ProbeOptions, env: DdsEnv, stop: Arc<AtomicBool>) -> Result<()> {
    let context = env.context()?;
    let mut node = probe_node(&context, o)?;
    let mut ends = Endpoints::create(&mut node, o)?;
    let spinner = SpinnerThread::start(&mut node)?;
    if let Some(harmonic) = o.profile_harmonic {
        publish_profile(&ends.profile, harmonic)?;
    }

    // Discovery.
    wait_for_discovery(Duration::from_secs(10), Some(&stop), || {
        (!o.publishes() && o.latency_steps == 0)
            || ends.shaft.get_subscription_count(&node) > 0
            || ends.joint.get_subscription_count(&node) > 0
    });

    if let Some(client) = &ends.setter {
        set_params::set_all(client, &o.set_params)?;
    }
    if o.bad && o.publishes() {
        publish_bad_profile(&ends.profile);
    }
    let tally = run_loop(o, &node, &mut ends, &stop);
    tally.print(o);
    spinner.stop(&node);
    Ok(())
}

/// The probe's node, `gearnoise_probe_<pid>`, reading `/rosout` when it listens.
fn probe_node(context: &Context, o: &ProbeOptions) -> Result<Node> {
    let name = NodeName::new("/", &format!("gearnoise_probe_{}", std::process::id()))
        .map_err(|e| NodeError::dds("node name", e))?;
    context
        .new_node(
            name,
            NodeOptions::new()
                .enable_rosout(false)
                .read_rosout(o.listen_s > 0.0),
        )
        .map_err(|e| NodeError::dds("creating the node", e))
}

/// What the probe publishes to and listens on.
struct Endpoints {
    shaft: Publisher<ShaftState>,
    joint: Publisher<JointState>,
    profile: Publisher<SurfaceProfile>,
    /// The node's outputs, when listening or measuring latency.
    outputs: Option<Outputs>,
    /// The "measured" republishing of `--echo`.
    echo: Option<Echo>,
    /// The parameter client of `--set-param`.
    setter: Option<ParamClient>,
}

impl Endpoints {
    /// Advertises and subscribes what `o` asks for, in the order the node sees them.
    fn create(node: &mut Node, o: &ProbeOptions) -> Result<Self> {
        let n = &o.names;
        let shaft = advertise(node, &n.shaft_state, &table::SHAFT_STATE)?;
        let joint = advertise(node, &n.joint_states, &table::JOINT_STATES)?;
        let profile = advertise(node, &n.surface_profile, &table::SURFACE_PROFILE)?;
        let listening = o.listen_s > 0.0 || o.latency_steps > 0;
        let outputs = if listening {
            Some(Outputs::subscribe(node, n)?)
        } else {
            None
        };
        let echo = match &o.echo {
            Some((topic, gain)) => Some(Echo::create(node, n, topic, *gain)?),
            None => None,
        };
        let setter = if o.set_params.is_empty() {
            None
        } else {
            Some(set_params::client(node, &o.set_node)?)
        };
        Ok(Endpoints {
            shaft,
            joint,
            profile,
            outputs,
            echo,
            setter,
        })
    }
}

/// Publishes a valid sinusoidal pinion profile of mesh harmonic `harmonic` (1 µm).
fn publish_profile(profile: &Publisher<SurfaceProfile>, harmonic: u32) -> Result<()> {
    let p = SurfaceProfile {
        header: Header::new(Time::from_nanos(wall_ns() as i64), "pinion"),
        gear: SurfaceProfile::PINION,
        kind: "sinusoidal".into(),
        amplitude_um: 1.0,
        harmonic,
        wavenumber_per_m: 800.0,
        coordinate: "roll".into(),
        phase_rad: 0.5,
        phase_distribution: "uniform".into(),
        seed: 1,
        ..SurfaceProfile::default()
    };
    profile
        .publish(p)
        .map_err(|e| NodeError::dds("publishing the profile", e))
}

/// Publishes one SurfaceProfile with wrong array lengths (for `--bad`).
fn publish_bad_profile(profile: &Publisher<SurfaceProfile>) {
    let mut p = SurfaceProfile {
        header: Header::new(Time::from_nanos(wall_ns() as i64), "gear"),
        gear: SurfaceProfile::PINION,
        kind: "random_phase".into(),
        amplitude_um: 1.0,
        harmonic: 1,
        wavenumber_per_m: 800.0,
        coordinate: "arc".into(),
        phase_distribution: "uniform".into(),
        ..SurfaceProfile::default()
    };
    p.phases_rad = vec![0.1, 0.2, 0.3]; // 28 teeth: wrong length
    let _ = profile.publish(p);
}

/// What the loop counted, printed when it ends.
struct Tally {
    /// Speed inputs published.
    published: u64,
    /// Blocks republished by `--echo`.
    echoed: u64,
    latency: Latency,
    /// RSS samples of `--watch-pid`, KiB.
    rss: Vec<u64>,
}

/// Publishes, echoes and listens until the time, the count or the latency
/// steps are done (or `stop`).
fn run_loop(o: &ProbeOptions, node: &Node, ends: &mut Endpoints, stop: &AtomicBool) -> Tally {
    let start = Instant::now();
    let period = Duration::from_secs_f64(1.0 / o.rate_hz.max(0.1));
    let mut k: u64 = 0;
    let mut latency = Latency::new(o.latency_steps);
    let mut rss = RssWatch::new(o.watch_pid);
    loop {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        let el = start.elapsed().as_secs_f64();
        if finished(o, k, el, &latency) {
            break;
        }
        let publishing = latency.active() || o.count.map_or(el < o.publish_s, |n| k < n);
        if publishing && start.elapsed() >= period * k as u32 {
            publish_input(o, ends, k, el, &mut latency);
            k += 1;
        }
        if let Some(echo) = &mut ends.echo {
            echo.forward(o.echo_bad);
        }
        if let Some(outputs) = &ends.outputs {
            outputs.drain(node, &mut latency);
        }
        rss.sample();
        std::thread::sleep(Duration::from_micros(500).min(period / 4));
    }
    Tally {
        published: k,
        echoed: ends.echo.as_ref().map_or(0, |e| e.count),
        latency,
        rss: rss.samples,
    }
}

/// Whether the loop is done after `k` inputs and `el` seconds.
fn finished(o: &ProbeOptions, k: u64, el: f64, latency: &Latency) -> bool {
    if latency.active() {
        latency.done() || el > 120.0
    } else {
        match o.count {
            Some(n) => k >= n && el >= o.listen_s,
            None => el >= o.publish_s.max(o.listen_s),
        }
    }
}

/// Publishes input `k` (`el` s after the start): the speed of the ramp or of
/// the latency step, spoilt every 5th message with `--bad`.
fn publish_input(o: &ProbeOptions, ends: &Endpoints, k: u64, el: f64, latency: &mut Latency) {
    let mut speed = match o.ramp_to_rpm {
        Some(end) if o.publish_s > 0.0 => {
            o.speed_rpm + (end - o.speed_rpm) * (el / o.publish_s).min(1.0)
        }
        _ => o.speed_rpm,
    };
    if latency.active() {
        speed = latency.speed(o.speed_rpm);
    }
    let mut torque = o.torque_nm;
    let now = wall_ns();
    let mut stamp = now as i64;
    if o.bad && k % 5 == 4 {
        match (k / 5) % 4 {
            0 => speed = f64::NAN,
            1 => speed = -100.0,
            2 => torque = 1.0e9,
            _ => stamp -= 100_000_000_000,
        }
    }
    let header = Header::new(Time::from_nanos(stamp), "pinion_shaft");
    let ok = match &o.joint {
        Some(jn) => ends
            .joint
            .publish(JointState {
                header,
                name: vec!["other".into(), jn.clone()],
                position: vec![0.0, 0.0],
                velocity: vec![0.0, speed * std::f64::consts::TAU / 60.0],
                effort: vec![0.0, torque],
            })
            .is_ok(),
        None => ends
            .shaft
            .publish(ShaftState {
                header,
                speed_rpm: speed,
                torque_nm: torque,
            })
            .is_ok(),
    };
    latency.sent(ok, now);
}

/// The RSS of `--watch-pid`, sampled every second.
struct RssWatch {
    pid: Option<u32>,
    samples: Vec<u64>,
    last: Instant,
}

impl RssWatch {
    fn new(pid: Option<u32>) -> Self {
        RssWatch {
            pid,
            samples: Vec::new(),
            last: Instant::now() - Duration::from_secs(2),
        }
    }

    /// Samples the RSS when a second has passed since the last sample.
    fn sample(&mut self) {
        if let Some(pid) = self.pid {
            if self.last.elapsed() >= Duration::from_secs(1) {
                if let Some(r) = rss_kib(pid) {
                    self.samples.push(r);
                }
                self.last = Instant::now();
            }
        }
    }
}

impl Tally {
    /// The closing lines: counts, latency quantiles, RSS samples.
    fn print(self, o: &ProbeOptions) {
        if o.publishes() {
            line(json!({"kind": "published", "count": self.published}));
        }
        if o.echo.is_some() {
            line(json!({"kind": "echoed", "count": self.echoed}));
        }
        if self.latency.active() {
            self.latency.print();
        }
        if !self.rss.is_empty() {
            line(json!({"kind": "rss_kib", "samples": self.rss}));
        }
    }
}

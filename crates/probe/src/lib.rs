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

use ros2_client::rcl_interfaces::{SetParametersRequest, SetParametersResponse};
use ros2_client::{Name, NodeName, NodeOptions, Parameter, ServiceMapping, ServiceTypeName};
use serde_json::json;

use gearnoise_core::config::Value;
use gearnoise_core::error::{Error, Result};
use gearnoise_messages::{Float64MultiArray, Header, JointState, ShaftState, SurfaceProfile, Time};
use gearnoise_node::params::to_ros;
use gearnoise_node::topics::{
    advertise, publisher, qos_profile, subscribe, wait_for_discovery, wall_ns, SpinnerThread,
};
use gearnoise_node::DdsEnv;
use gearnoise_session::session::topics::{self as table, TopicNames, TopicQos};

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
    let name = NodeName::new("/", &format!("gearnoise_probe_{}", std::process::id()))
        .map_err(|e| Error::dds("node name", e))?;
    let mut node = context
        .new_node(
            name,
            NodeOptions::new()
                .enable_rosout(false)
                .read_rosout(o.listen_s > 0.0),
        )
        .map_err(|e| Error::dds("creating the node", e))?;
    let n = &o.names;
    let shaft = advertise(&mut node, &n.shaft_state, &table::SHAFT_STATE)?;
    let joint = advertise(&mut node, &n.joint_states, &table::JOINT_STATES)?;
    let profile = advertise(&mut node, &n.surface_profile, &table::SURFACE_PROFILE)?;
    let listening = o.listen_s > 0.0 || o.latency_steps > 0;
    let subs = if listening {
        Some((
            subscribe(&mut node, &n.vibration, &table::VIBRATION)?,
            subscribe(&mut node, &n.harmonics, &table::HARMONICS)?,
            subscribe(&mut node, &n.diagnostics, &table::DIAGNOSTICS)?,
            subscribe(&mut node, &n.comparison, &table::COMPARISON)?,
        ))
    } else {
        None
    };
    let echo = match &o.echo {
        Some((topic, gain)) => Some((
            subscribe(&mut node, &n.vibration, &table::VIBRATION)?,
            publisher::<Float64MultiArray>(&mut node, topic, table::VIBRATION.qos)?,
            *gain,
        )),
        None => None,
    };
    let mut echoed: u64 = 0;
    let setter = if o.set_params.is_empty() {
        None
    } else {
        let sq = qos_profile(TopicQos {
            reliable: true,
            transient_local: false,
            depth: 10,
        });
        let (ns, base) = o.set_node.rsplit_once('/').unwrap_or(("/", &o.set_node));
        let ns = if ns.is_empty() { "/" } else { ns };
        Some(
            node.create_client::<SetParametersRequest, SetParametersResponse>(
                ServiceMapping::Enhanced,
                &Name::new(
                    &format!("{}/{base}", ns.trim_end_matches('/')).replace("//", "/"),
                    "set_parameters",
                )
                .map_err(|e| Error::dds("service name", e))?,
                &ServiceTypeName::new("rcl_interfaces", "SetParameters"),
                sq.clone(),
                sq,
            )
            .map_err(|e| Error::dds("parameter client", e))?,
        )
    };
    let spinner = SpinnerThread::start(&mut node)?;
    if let Some(harmonic) = o.profile_harmonic {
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
            .map_err(|e| Error::dds("publishing the profile", e))?;
    }

    // Discovery.
    wait_for_discovery(Duration::from_secs(10), Some(&stop), || {
        (!o.publishes() && o.latency_steps == 0)
            || shaft.get_subscription_count(&node) > 0
            || joint.get_subscription_count(&node) > 0
    });

    if let Some(client) = &setter {
        for assignment in &o.set_params {
            let (pname, text) = assignment
                .split_once('=')
                .ok_or_else(|| Error::invalid("--set-param", assignment, "name=value"))?;
            let value: serde_norway::Value = serde_norway::from_str(text)
                .map_err(|e| Error::invalid("--set-param", text, e.to_string()))?;
            let v = match value {
                serde_norway::Value::Bool(b) => Value::Bool(b),
                serde_norway::Value::Number(x) if x.is_i64() => Value::Int(x.as_i64().unwrap_or(0)),
                serde_norway::Value::Number(x) => Value::Float(x.as_f64().unwrap_or(f64::NAN)),
                _ => Value::Word(text.to_string()),
            };
            let req = SetParametersRequest {
                parameter: vec![Parameter {
                    name: pname.to_string(),
                    value: to_ros(&v),
                }
                .into()],
            };
            let mut answer = None;
            'tries: for _ in 0..5 {
                let Ok(id) = client.send_request(req.clone()) else {
                    std::thread::sleep(Duration::from_millis(200));
                    continue;
                };
                let t = Instant::now();
                while t.elapsed() < Duration::from_secs(2) {
                    if let Ok(Some((rid, resp))) = client.receive_response() {
                        if rid == id {
                            answer = Some(resp);
                            break 'tries;
                        }
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
            }
            match answer {
                Some(r) => {
                    for res in r.results {
                        line(
                            json!({"kind": "set_parameter", "name": pname, "successful": res.successful, "reason": res.reason}),
                        );
                    }
                }
                None => {
                    line(json!({"kind": "set_parameter", "name": pname, "error": "no response"}))
                }
            }
        }
    }

    if o.bad && o.publishes() {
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

    let start = Instant::now();
    let period = Duration::from_secs_f64(1.0 / o.rate_hz.max(0.1));
    let mut k: u64 = 0;
    // Per step: to the first block ending after its stamp (the first that uses it), and to
    // the first block starting at the new speed (an upper bound).
    let mut latencies: Vec<f64> = Vec::new();
    let mut full_block: Vec<f64> = Vec::new();
    let mut first_use: Option<f64> = None;
    let mut step_sent: Option<(f64, u64)> = None; // (speed, wall ns sent)
    let mut step = 0usize;
    let mut rss: Vec<u64> = Vec::new();
    let mut last_rss = Instant::now() - Duration::from_secs(2);
    let total = o.publish_s.max(o.listen_s);
    let latency_mode = o.latency_steps > 0;
    let mut next_step_at = Instant::now() + Duration::from_millis(300);
    loop {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        let el = start.elapsed().as_secs_f64();
        let done = match o.count {
            Some(n) => k >= n && el >= o.listen_s,
            None => el >= total,
        };
        if !latency_mode && done {
            break;
        }
        if latency_mode && step >= o.latency_steps && step_sent.is_none() {
            break;
        }
        if latency_mode && el > 120.0 {
            break;
        }
        let publishing = latency_mode || o.count.map_or(el < o.publish_s, |n| k < n);
        if publishing && start.elapsed() >= period * k as u32 {
            let mut speed = match o.ramp_to_rpm {
                Some(end) if o.publish_s > 0.0 => {
                    o.speed_rpm + (end - o.speed_rpm) * (el / o.publish_s).min(1.0)
                }
                _ => o.speed_rpm,
            };
            if latency_mode {
                if step_sent.is_none() && Instant::now() >= next_step_at && step < o.latency_steps {
                    step += 1;
                    step_sent = Some((o.speed_rpm + step as f64, 0));
                }
                if let Some((s, _)) = step_sent {
                    speed = s;
                } else {
                    speed = o.speed_rpm + step as f64;
                }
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
                Some(jn) => joint
                    .publish(JointState {
                        header,
                        name: vec!["other".into(), jn.clone()],
                        position: vec![0.0, 0.0],
                        velocity: vec![0.0, speed * std::f64::consts::TAU / 60.0],
                        effort: vec![0.0, torque],
                    })
                    .is_ok(),
                None => shaft
                    .publish(ShaftState {
                        header,
                        speed_rpm: speed,
                        torque_nm: torque,
                    })
                    .is_ok(),
            };
            if let Some((s, 0)) = step_sent {
                if ok {
                    step_sent = Some((s, now));
                }
            }
            k += 1;
        }
        if let Some((vib, out, gain)) = &echo {
            while let Ok(Some((m, _))) = vib.take() {
                let data = m.accel_px.iter().map(|v| v * gain).collect();
                let _ = out.publish(Float64MultiArray {
                    data,
                    ..Float64MultiArray::default()
                });
                echoed += 1;
                if o.echo_bad && echoed.is_multiple_of(10) {
                    let _ = out.publish(Float64MultiArray::default());
                }
            }
        }
        if let Some((vib, harm, diag, cmp)) = &subs {
            while let Ok(Some((m, _))) = vib.take() {
                let recv = wall_ns();
                // The first block that uses the step: the first one ending after its stamp
                // (inputs take effect from the first output sample at or after their stamp).
                let end_ns = m.header.stamp.as_nanos() as f64
                    + m.accel_px.len() as f64 / m.sample_rate_hz * 1e9;
                if let Some((s, sent)) = step_sent {
                    let ms = recv.saturating_sub(sent) as f64 * 1e-6;
                    if sent > 0 && end_ns > sent as f64 && first_use.is_none() {
                        first_use = Some(ms);
                    }
                    if sent > 0 && m.speed_rpm == s {
                        latencies.extend(first_use.take());
                        full_block.push(ms);
                        step_sent = None;
                        next_step_at = Instant::now() + Duration::from_millis(200);
                    }
                }
                if !latency_mode {
                    line(
                        json!({"kind": "vibration", "stamp_ns": m.header.stamp.as_nanos(), "recv_ns": recv,
                        "speed_rpm": m.speed_rpm, "torque_nm": m.torque_nm, "samples": m.accel_px.len(),
                        "sample_rate_hz": m.sample_rate_hz, "mesh_phase": m.mesh_phase,
                        "finite": m.accel_px.iter().chain(&m.dte_um).all(|x| x.is_finite())}),
                    );
                }
            }
            while let Ok(Some((m, _))) = harm.take() {
                if !latency_mode {
                    line(
                        json!({"kind": "harmonics", "stamp_ns": m.header.stamp.as_nanos(), "speed_rpm": m.speed_rpm,
                        "torque_nm": m.torque_nm, "mesh_frequency_hz": m.mesh_frequency_hz,
                        "spl_px_db": m.harmonics.iter().map(|h| h.spl_px_db).collect::<Vec<_>>(),
                        "spl_py_db": m.harmonics.iter().map(|h| h.spl_py_db).collect::<Vec<_>>()}),
                    );
                }
            }
            while let Ok(Some((m, _))) = cmp.take() {
                line(
                    json!({"kind": "comparison", "stamp_ns": m.header.stamp.as_nanos(), "speed_rpm": m.speed_rpm,
                    "order": m.order, "measured_db": m.measured_db, "predicted_db": m.predicted_db,
                    "difference_db": m.difference_db, "rms_difference_db": m.rms_difference_db}),
                );
            }
            if let Some(rosout) = node.rosout_subscription() {
                while let Ok(Some((m, _))) = rosout.take() {
                    line(json!({"kind": "rosout", "level": m.level, "name": m.name, "msg": m.msg}));
                }
            }
            while let Ok(Some((m, _))) = diag.take() {
                for s in m.status {
                    let values: serde_json::Map<String, serde_json::Value> = s
                        .values
                        .iter()
                        .map(|kv| (kv.key.clone(), kv.value.clone().into()))
                        .collect();
                    line(
                        json!({"kind": "diagnostics", "level": s.level, "name": s.name, "message": s.message, "values": values}),
                    );
                }
            }
        }
        if let Some(pid) = o.watch_pid {
            if last_rss.elapsed() >= Duration::from_secs(1) {
                if let Some(r) = rss_kib(pid) {
                    rss.push(r);
                }
                last_rss = Instant::now();
            }
        }
        std::thread::sleep(Duration::from_micros(500).min(period / 4));
    }
    if o.publishes() {
        line(json!({"kind": "published", "count": k}));
    }
    if o.echo.is_some() {
        line(json!({"kind": "echoed", "count": echoed}));
    }
    if latency_mode {
        for (what, mut v) in [("first_use", latencies), ("full_block", full_block)] {
            v.sort_by(f64::total_cmp);
            let q = |p: f64| {
                v.get(((v.len() as f64 - 1.0) * p).round() as usize)
                    .copied()
            };
            line(json!({"kind": "latency_ms", "to": what, "count": v.len(),
                "p50": q(0.5), "p99": q(0.99), "max": v.last()}));
        }
    }
    if !rss.is_empty() {
        line(json!({"kind": "rss_kib", "samples": rss}));
    }
    spinner.stop(&node);
    Ok(())
}

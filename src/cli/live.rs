//! `--live [ADDR:]PORT` of `node`, `demo`, `play` and `replay`: the Foxglove live view
//! (the crate `gearnoise-viewer`; docs/live-view.md).

use std::time::Duration;

use clap::Args;

use crate::config::typed::LiveParams;
use crate::config::{ParamSet, Value};
use gearnoise_viewer::{is_loopback, Limits, LiveOptions, LiveView};

#[derive(Debug, Args)]
pub struct LiveArgs {
    /// Serve every recorded topic to Foxglove on ws://ADDR:PORT (ADDR defaults to
    /// 127.0.0.1; sets live.enabled, live.address and live.port).
    #[arg(long, value_name = "[ADDR:]PORT")]
    live: Option<String>,
}

/// `[ADDR:]PORT` (ADDR an IPv4 address, a host name or `[IPv6]`) as (address, port).
pub fn parse_live(text: &str) -> anyhow::Result<(Option<String>, u16)> {
    let bad = |why: &str| crate::Error::invalid("--live", text, why);
    let (addr, port) = match text.rsplit_once(':') {
        Some((a, p)) => (Some(a.trim_start_matches('[').trim_end_matches(']')), p),
        None => (None, text),
    };
    let port: u16 =
        port.parse().ok().filter(|p| *p > 0).ok_or_else(|| {
            bad("[ADDR:]PORT with a port in [1, 65535], e.g. 8765 or 127.0.0.1:8765")
        })?;
    if addr.is_some_and(str::is_empty) {
        return Err(bad("an address before the colon, e.g. 127.0.0.1:8765").into());
    }
    Ok((addr.map(str::to_string), port))
}

impl LiveArgs {
    /// The `live.*` parameters of `params` with `--live` applied over them. `--live`
    /// changes a copy only: the parameter set the bag records is the same with or
    /// without it, so a run's recording does not depend on whether it was watched.
    pub fn settings(&self, params: &ParamSet) -> anyhow::Result<LiveParams> {
        let mut live = params.typed().live;
        if let Some(text) = &self.live {
            let (addr, port) = parse_live(text)?;
            live.enabled = true;
            live.port = port;
            if let Some(a) = addr {
                // Validated as the parameter would be.
                let mut check = params.clone();
                check.apply_set(&format!("live.address={}", Value::Word(a).to_yaml_flow()))?;
                live.address = check.typed().live.address;
            }
        }
        Ok(live)
    }
}

/// The live view when `live.enabled`: started, its URL and limits on stderr, with a
/// warning naming the address when it is not loopback.
pub fn start(live: &LiveParams) -> anyhow::Result<Option<LiveView>> {
    if !live.enabled {
        return Ok(None);
    }
    let options = LiveOptions {
        address: live.address.clone(),
        port: live.port,
        limits: Limits::default(),
    };
    let view = LiveView::start(&options)?;
    if !is_loopback(&live.address) {
        eprintln!(
            "gearnoise: warning: the live view listens on {} ({}), beyond this machine: anyone who can reach it sees every topic",
            live.address,
            view.address()
        );
    }
    let l = view.limits();
    eprintln!(
        "live view: ws://{} (at most {} clients, {} messages queued per client, {} between the session and the server)",
        view.address(),
        l.max_clients,
        l.client_queue,
        gearnoise_viewer::QUEUE_MESSAGES
    );
    Ok(Some(view))
}

/// With `--wait S`: waits for a first viewer's subscriptions, saying so when none came.
pub fn wait_for_viewer(view: Option<&LiveView>, wait_s: f64) {
    if let Some(v) = view {
        if !v.wait_for_viewer(Duration::from_secs_f64(wait_s)) {
            eprintln!("live view: no viewer after {wait_s} s: starting anyway");
        }
    }
}

/// Stops the live view and prints what it sent and dropped.
pub fn finish(view: Option<LiveView>) {
    if let Some(v) = view {
        let s = v.finish();
        eprintln!(
            "live view: {} messages sent, {} dropped (queue full), {} connections refused",
            s.forwarded, s.dropped, s.refused
        );
    }
}

#[cfg(test)]
mod tests {
    use super::parse_live;

    #[test]
    fn live_takes_a_port_and_an_optional_address() {
        assert_eq!(parse_live("8765").unwrap(), (None, 8765));
        assert_eq!(
            parse_live("0.0.0.0:9000").unwrap(),
            (Some("0.0.0.0".into()), 9000)
        );
        assert_eq!(
            parse_live("[::1]:9000").unwrap(),
            (Some("::1".into()), 9000)
        );
        for bad in ["", "0", "70000", "host:", ":80", "x"] {
            assert!(parse_live(bad).is_err(), "{bad}");
        }
    }
}

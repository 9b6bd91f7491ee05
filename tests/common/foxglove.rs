//! The live view's test client (`tests/foxglove/client.mjs`): the npm packages of
//! `tests/foxglove/package.json`, pinned by its committed `package-lock.json`, installed
//! with `npm ci` into `target/foxglove-client` once per lockfile (a marker file holds the
//! lockfile it was installed from, so a re-run needs no network), under a cross-process
//! lock. Any failure panics with npm's output: the live-view tests never skip.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;

use super::python::{run, target_dir, DirLock};
use gearnoise::recording::BagReader;
use serde_json::Value;

fn source_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("foxglove")
}

fn setup() -> PathBuf {
    let dir = target_dir().join("foxglove-client");
    let _lock = DirLock::acquire(target_dir().join("foxglove-client.lock"));
    let lockfile = fs::read_to_string(source_dir().join("package-lock.json")).expect("lockfile");
    let marker = dir.join(".gearnoise-lockfile");
    let installed = dir
        .join("node_modules")
        .join("@foxglove")
        .join("ws-protocol");
    if !(fs::read_to_string(&marker).is_ok_and(|m| m == lockfile) && installed.exists()) {
        fs::create_dir_all(&dir).expect("create target/foxglove-client");
        for f in ["package.json", "package-lock.json"] {
            fs::copy(source_dir().join(f), dir.join(f)).expect("copy the package files");
        }
        run(
            Command::new("npm")
                .args(["ci", "--no-audit", "--no-fund", "--prefer-offline"])
                .current_dir(&dir),
            "npm ci of tests/foxglove (Node.js 18+ and npm are needed)",
        );
        fs::write(&marker, &lockfile).expect("write the npm marker");
    }
    // The script runs from the install, so that its imports resolve there.
    fs::copy(source_dir().join("client.mjs"), dir.join("client.mjs")).expect("copy client.mjs");
    dir
}

/// The installed client's directory (installing on first use).
pub fn client_dir() -> PathBuf {
    static READY: OnceLock<PathBuf> = OnceLock::new();
    READY.get_or_init(setup).clone()
}

/// The arguments of `node` running the client on `url` with one connection per `specs`
/// entry (see client.mjs), writing its JSON to `out` (run it in [`client_dir`]).
pub fn client_args(url: &str, out: &Path, specs: &[&str], timeout_ms: u64) -> Vec<String> {
    let mut args = vec![
        client_dir().join("client.mjs").display().to_string(),
        "--url".into(),
        url.into(),
        "--timeout-ms".into(),
        timeout_ms.to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    for s in specs {
        args.extend(["--client".to_string(), s.to_string()]);
    }
    args
}

/// Starts the client ([`client_args`]) on this machine's loopback.
pub fn spawn_client(url: &str, out: &Path, specs: &[&str], timeout_ms: u64) -> Child {
    Command::new("node")
        .args(client_args(url, out, specs, timeout_ms))
        .current_dir(client_dir())
        .stdout(Stdio::null())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("start node")
}

/// The clients of the client's JSON document at `out`.
pub fn read_clients(out: &Path) -> Vec<Value> {
    let text = fs::read(out).unwrap_or_else(|e| panic!("{out:?}: {e}"));
    let doc: Value = serde_json::from_slice(&text).unwrap();
    doc["clients"].as_array().unwrap().clone()
}

/// Messages per topic, in order: (log time ns, CDR payload).
pub type ByTopic = BTreeMap<String, Vec<(u64, Vec<u8>)>>;

/// Every message of the bag at `dir`.
pub fn bag_messages(dir: &Path) -> ByTopic {
    let reader = BagReader::open(dir).unwrap();
    let mut by_topic = ByTopic::new();
    for m in reader.messages() {
        let m = m.unwrap();
        by_topic
            .entry(m.topic.topic.clone())
            .or_default()
            .push((m.log_time, m.data));
    }
    by_topic
}

fn unhex(s: &str) -> Vec<u8> {
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
        .collect()
}

/// A client's messages on its CDR channels (those the bag has).
pub fn client_messages(client: &Value) -> ByTopic {
    let cdr: Vec<&str> = client["channels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["encoding"] == "cdr")
        .map(|c| c["topic"].as_str().unwrap())
        .collect();
    let mut by_topic = ByTopic::new();
    for m in client["messages"].as_array().unwrap() {
        let topic = m["topic"].as_str().unwrap();
        if cdr.contains(&topic) {
            let t: u64 = m["t"].as_str().unwrap().parse().unwrap();
            by_topic
                .entry(topic.to_string())
                .or_default()
                .push((t, unhex(m["hex"].as_str().unwrap())));
        }
    }
    by_topic
}

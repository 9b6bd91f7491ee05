//! A Python virtualenv with the independent MCAP/rosbag2 readers, made once per target dir.
//!
//! `python3 -m venv target/pyenv`, then `pip install` of [`REQUIREMENTS`], guarded by a lock
//! (test threads wait on a `OnceLock`; concurrent test processes on the lock directory
//! `target/pyenv.lock`, created atomically, holding the owner's pid so that a lock left by a
//! killed process is taken over) and recorded in a marker file so later runs skip it. Any failure panics with the
//! tool's output: the independent-reader tests never skip.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Pinned packages: the independent MCAP/rosbag2 readers, Cyclone DDS (the interop peer),
/// the Parquet readers (pyarrow, DuckDB), and for the gearnoise Python package
/// (tests/python_package.rs) its builder maturin, Dask and matplotlib (examples/fleet.py).
pub const REQUIREMENTS: [&str; 9] = [
    "mcap==1.6.0",
    "mcap-ros2-support==0.6.0",
    "rosbags==0.11.9",
    "cyclonedds==11.0.1",
    "pyarrow==27.0.0",
    "duckdb==2.0.1",
    "maturin==1.16.0",
    "dask[distributed]==2026.11.0",
    "matplotlib==3.11.2",
];

pub fn target_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target")
}

pub fn run(cmd: &mut Command, what: &str) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Cross-process lock: a directory created atomically, removed on drop.
pub struct DirLock(PathBuf);

impl DirLock {
    pub fn acquire(path: PathBuf) -> DirLock {
        let start = Instant::now();
        loop {
            match fs::create_dir(&path) {
                Ok(()) => {
                    fs::write(path.join("pid"), std::process::id().to_string())
                        .expect("write lock pid");
                    return DirLock(path);
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let owner = fs::read_to_string(path.join("pid")).ok();
                    let alive = owner
                        .as_deref()
                        .is_some_and(|pid| Path::new("/proc").join(pid.trim()).exists());
                    if owner.is_some() && !alive {
                        // Left by a killed process: take it over.
                        let _ = fs::remove_dir_all(&path);
                        continue;
                    }
                    assert!(
                        start.elapsed() < Duration::from_secs(900),
                        "{path:?} held for 15 min by pid {owner:?}"
                    );
                    std::thread::sleep(Duration::from_millis(200));
                }
                Err(e) => panic!("cannot create {path:?}: {e}"),
            }
        }
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// `python -m pip install ARGS` (not bin/pip: a venv copied from another checkout keeps
/// that checkout's path in its scripts' shebangs).
fn pip_install(python: &Path, args: &[&str], what: &str) {
    run(
        Command::new(python)
            .args(["-m", "pip", "install", "--disable-pip-version-check"])
            .arg("--quiet")
            .args(args),
        what,
    );
}

fn setup() -> PathBuf {
    let target = target_dir();
    fs::create_dir_all(&target).expect("create target/");
    let env = target.join("pyenv");
    let python = env.join("bin").join("python");
    let marker = env.join(".gearnoise-requirements");
    let wanted = REQUIREMENTS.join("\n");
    let lock = DirLock::acquire(target.join("pyenv.lock"));
    if fs::read_to_string(&marker).is_ok_and(|m| m == wanted) && python.exists() {
        return python;
    }
    if !python.exists() {
        run(
            Command::new("python3").args(["-m", "venv"]).arg(&env),
            "python3 -m venv target/pyenv",
        );
    }
    pip_install(
        &python,
        &REQUIREMENTS,
        "pip install of the independent readers",
    );
    fs::write(&marker, wanted).expect("write the pyenv marker");
    drop(lock);
    python
}

/// The virtualenv's python, installing it on first use.
pub fn python() -> PathBuf {
    static READY: OnceLock<PathBuf> = OnceLock::new();
    READY.get_or_init(setup).clone()
}

/// Builds the gearnoise wheel (`python/`, maturin, release, in the workspace's target dir
/// so the compiled dependencies are shared) and installs it into the virtualenv, once per
/// test process, under a cross-process lock; returns the virtualenv's python.
pub fn with_gearnoise() -> PathBuf {
    static READY: OnceLock<PathBuf> = OnceLock::new();
    READY
        .get_or_init(|| {
            let python = python();
            let target = target_dir();
            let _lock = DirLock::acquire(target.join("pywheel.lock"));
            let wheels = target.join("wheels");
            let _ = fs::remove_dir_all(&wheels);
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            run(
                Command::new(&python)
                    .current_dir(root)
                    .args(["-m", "maturin", "build", "--release", "--quiet"])
                    .args(["-m", "python/Cargo.toml"])
                    .arg("--target-dir")
                    .arg(&target)
                    .arg("-o")
                    .arg(&wheels)
                    .arg("-i")
                    .arg(&python),
                "maturin build of python/",
            );
            let wheel = fs::read_dir(&wheels)
                .expect("maturin wrote target/wheels")
                .map(|e| e.unwrap().path())
                .find(|p| p.extension().is_some_and(|x| x == "whl"))
                .expect("a wheel in target/wheels");
            let wheel = wheel.display().to_string();
            let args = ["--no-deps", "--force-reinstall", wheel.as_str()];
            pip_install(&python, &args, "pip install of the gearnoise wheel");
            python
        })
        .clone()
}

/// Runs `tests/python/<script>` with `args` and parses its JSON output; panics with the
/// script's output on failure.
pub fn run_script(script: &str, args: &[&Path]) -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("python")
        .join(script);
    let out = Command::new(python())
        .arg(&path)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{script}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{script} {args:?} failed ({}):\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{script}: output is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

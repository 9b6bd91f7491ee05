//! The real `gearnoise` binary, run from the repository root, and the
//! bad-input contract: exit code 2, one line on stderr, nothing on stdout.

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");

pub fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// [`run`], asserting that it succeeded (the failure shows its stderr).
pub fn succeeded(args: &[&str]) -> Output {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The standard output of [`succeeded`], as text.
pub fn stdout_of(args: &[&str]) -> String {
    String::from_utf8(succeeded(args).stdout).unwrap()
}

/// Assert the bad-input contract and return the one stderr line.
pub fn rejected(args: &[&str], mentions: &[&str]) -> String {
    let out = run(args);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr:?}");
    assert!(stderr.ends_with('\n'));
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    for m in mentions {
        assert!(
            stderr.contains(m),
            "{args:?}: {stderr:?} should mention {m:?}"
        );
    }
    stderr
}

/// [`run`], killed after `secs` seconds: None if it had not finished by then
/// (a hang), else its output (collected in files, so a chatty child never
/// blocks on a full pipe).
pub fn run_within(args: &[&str], secs: u64) -> Option<Output> {
    use std::io::{Read, Seek};
    use std::time::{Duration, Instant};
    let (mut out, mut err) = (tempfile::tempfile().unwrap(), tempfile::tempfile().unwrap());
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(out.try_clone().unwrap())
        .stderr(err.try_clone().unwrap())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(secs);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            child.kill().unwrap();
            child.wait().unwrap();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let read = |f: &mut std::fs::File| {
        let mut v = Vec::new();
        f.rewind().unwrap();
        f.read_to_end(&mut v).unwrap();
        v
    };
    Some(Output {
        status,
        stdout: read(&mut out),
        stderr: read(&mut err),
    })
}

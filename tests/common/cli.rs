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

//! Unattended on any input (issue 13): hostile bags, parameters and files
//! end in bounded time with a one-line error or a correct result.

mod common;

use std::path::Path;

use common::bags::edited_bag;
use common::cli::run_within;
use gearnoise::recording::BagReader;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A bag whose last message is logged at the end of the u64 nanosecond
/// range (CRCs valid) replays in bounded time: the session does not step
/// past the representable clock.
#[test]
fn a_last_log_time_at_the_end_of_the_clock_replays_in_bounded_time() {
    let tmp = tempfile::tempdir().unwrap();
    let src = Path::new("bags/runup");
    let last = BagReader::open(src).unwrap().time_range().unwrap().1;
    for late in [u64::MAX, 17_000_000_000_000_000_000] {
        let bag = tmp.path().join(format!("late_{late}"));
        edited_bag(
            src,
            &bag,
            |t| t.to_owned(),
            |m| {
                let t = if m.log_time == last { late } else { m.log_time };
                Some((t, m.data.clone()))
            },
        );
        let out = tmp.path().join(format!("out_{late}"));
        let o = run_within(&["replay", s(&bag), "-o", s(&out)], 60)
            .unwrap_or_else(|| panic!("replay of a message at {late} ns did not end in 60 s"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{late}: {err}");
        let replayed = BagReader::open(&out).unwrap();
        assert_eq!(replayed.time_range().unwrap().1, late);
    }
}

#!/bin/bash
# The known-answer comparison of an hour at 51.2 kHz with 2026 epoch stamps, end to
# end (issue 14 item 2; not run in CI): writes a 2.3 GB bag in a temporary folder,
# runs `gearnoise compare` on it, checks every window against the known gain and
# delay, and prints compare's wall time and peak resident memory. Needs ~3 GB of
# free disk under $TMPDIR and ~8 GB of memory.
#
# usage: scripts/compare-hour.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --test compare an_hour_at_51_2_khz -- --ignored --nocapture 2>&1 |
    grep -E '^(hour:|test |test result)|panicked'

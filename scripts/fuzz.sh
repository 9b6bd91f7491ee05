#!/bin/sh
# Coverage-guided fuzzing of every harness of tests/fuzz/harnesses.rs with libFuzzer
# (`cargo fuzz`, targets in fuzz/). Not run in CI: the seeded smoke run of the same
# harnesses is `cargo test --release --test fuzz`. See docs/fuzzing.md.
#
# usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 300 s, every target)
# Each target stops after FUZZ_RUNS cases (default 1000000, the goal of issue 13; -1: no
# limit) or SECONDS_PER_TARGET, whichever comes first.
#
# Stable Rust: RUSTC_BOOTSTRAP=1 lets cargo-fuzz pass its nightly-only flags
# (-Zsanitizer, -Cllvm-args for SanitizerCoverage). No sanitizer by default (FUZZ_SANITIZER=
# address to add ASan, about half the speed); debug assertions are on (integer overflow is
# a crash); 16 codegen units (cargo-fuzz's default of 1 makes the build of the whole
# dependency tree far slower on a small machine). One process, one job. Per target: the corpus grows in
# fuzz/corpus/TARGET (seeded from the harness's corpus), crashers land in
# fuzz/artifacts/TARGET, the log in fuzz/logs/TARGET.log; the summary line printed is
# cases executed, corpus (files, bytes) and libFuzzer's cov/ft counts.
set -eu
cd "$(dirname "$0")/.."
SECONDS_PER=${1:-300}
[ $# -gt 0 ] && shift
TARGETS=${*:-"mcap_read mcap_recover cdr_typed cdr_dynamic msg_schema metadata_yaml param_yaml param_set csv_stiffness csv_traces csv_transfer field_path"}
SANITIZER=${FUZZ_SANITIZER:-none}
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
export RUSTC_BOOTSTRAP=1
mkdir -p fuzz/logs
FLAGS="--release --sanitizer $SANITIZER --debug-assertions --codegen-units 16"
# shellcheck disable=SC2086
cargo fuzz build $FLAGS >&2 # every target (cargo fuzz run builds only when stale)
status=0
for t in $TARGETS; do
    mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
    log="fuzz/logs/$t.log"
    # The harness's own length cap (tests/fuzz/harnesses.rs).
    case $t in
    mcap_*) max_len=65536 ;;
    msg_schema | csv_*) max_len=8192 ;;
    metadata_yaml | param_yaml) max_len=16384 ;;
    field_path) max_len=1024 ;;
    *) max_len=4096 ;;
    esac
    # -rss_limit_mb: a case that allocates more than 2 GB is a crash (bounded memory);
    # -timeout: a case running 10 s is a hang.
    # shellcheck disable=SC2086
    if GEARNOISE_FUZZ_SEEDS="fuzz/corpus/$t" cargo fuzz run $FLAGS "$t" "fuzz/corpus/$t" -- \
        -max_total_time="$SECONDS_PER" -runs="${FUZZ_RUNS:-1000000}" -max_len="$max_len" -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="fuzz/artifacts/$t/" \
        >"$log" 2>&1; then
        result=ok
    else
        result="CRASH (see $log, fuzz/artifacts/$t)"
        status=1
    fi
    cases=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1)
    files=$(ls "fuzz/corpus/$t" | wc -l)
    bytes=$(du -sb "fuzz/corpus/$t" | cut -f1)
    took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
    echo "$t: ${cases:-?} cases in ${took:-$SECONDS_PER} s, corpus $files files ($bytes bytes), $cov: $result"
done
exit $status

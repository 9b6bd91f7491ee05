#!/usr/bin/env bash
# The live view's cost in the node (issue 17's performance section): the node at its
# defaults (51.2 kHz, 10 ms blocks) driven by `gearnoise probe --latency N`, without a
# viewer and with `--live` and the Foxglove test client subscribed to every channel
# (tests/foxglove/client.mjs, installed by `cargo test --release --test live` into
# target/foxglove-client), the two alternating for ROUNDS rounds (this machine's speed
# drifts within minutes: interleaved runs compare like with like). Prints, per run, the
# node's CPU time (user + system, all its threads) per computed block, the same split by
# thread name (/proc/PID/task/*: where the cost is), and the probe's input -> first-output
# latency.
#
# As root, inside a network namespace of its own (DDS multicast never leaves the machine);
# everything listens on the namespace's loopback only. Not run in CI.
# PERF=FILE also samples the node with `perf record` (cpu-clock) over the probe into
# FILE.MODE.ROUND (PERF_CALLS=1: with call graphs).
# Usage: scripts/live_bench.sh [STEPS] [ROUNDS]   (speed steps of `probe --latency`,
# default 200; rounds of without/with, default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-200}
ROUNDS=${2:-1}
BIN=${BIN:-target/release/gearnoise}
CLIENT=target/foxglove-client/client.mjs
[ -x "$BIN" ] || { echo "build first: cargo build --release" >&2; exit 2; }
[ -f "$CLIENT" ] || { echo "install the client first: cargo test --release --test live" >&2; exit 2; }
NS=gn_livebench_$$
OUT=$(mktemp -d)
cleanup() {
    for p in $(ip netns pids "$NS" 2>/dev/null); do kill -KILL "$p" 2>/dev/null || true; done
    ip netns del "$NS" 2>/dev/null || true
    rm -rf "$OUT"
}
trap cleanup EXIT
ip netns add "$NS"
ip -n "$NS" link set lo up
ip -n "$NS" link set lo multicast on
ip -n "$NS" route add 224.0.0.0/4 dev lo
ENV=(env ROS_DISTRO=jazzy RUST_LOG=warn,rustdds=error)
inns() { ip netns exec "$NS" "${ENV[@]}" "$@"; }
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
# Per thread: "tid name ticks" (the name is the comm, spaces squeezed out).
threads() {
    for t in /proc/"$1"/task/*; do
        local name stat
        name=$(tr -d ' \n' < "$t/comm" 2>/dev/null) || continue
        stat=$(cat "$t/stat" 2>/dev/null) || continue
        stat=${stat##*) }
        # shellcheck disable=SC2086
        set -- $stat
        echo "${t##*/} $name $(( ${12} + ${13} ))"
    done
}
hz=$(getconf CLK_TCK)

run() {
    local mode=$1 round=$2
    local live=()
    [ "$mode" = with ] && live=(--live 127.0.0.1:8765)
    # ip netns exec and env exec the node: $! is its pid.
    ip netns exec "$NS" "${ENV[@]}" "$BIN" node "${live[@]}" --record "$OUT/bag-$mode-$round" \
        2> "$OUT/node-$mode.err" &
    local node=$!
    sleep 2
    if [ "$mode" = with ]; then
        (cd target/foxglove-client && inns node client.mjs --url ws://127.0.0.1:8765 \
            --out "$OUT/client.json" --timeout-ms 900000 --client full) &
        sleep 2
    fi
    threads "$node" > "$OUT/threads-before"
    local before after
    before=$(ticks "$node")
    local perf=
    if [ -n "${PERF:-}" ]; then
        perf record -q -e cpu-clock -F 4000 ${PERF_CALLS:+-g} \
            -p "$node" -o "$PERF.$mode.$round" 2>/dev/null &
        perf=$!
    fi
    inns "$BIN" probe --latency "$STEPS" > "$OUT/probe-$mode.json"
    [ -n "$perf" ] && { kill -INT "$perf"; wait "$perf" || true; }
    after=$(ticks "$node")
    threads "$node" > "$OUT/threads-after"
    kill -INT "$node"
    wait "$node" || true
    [ "$mode" = with ] && wait || true
    local blocks cpu_s
    blocks=$(grep -o 'stopped after [0-9]*' "$OUT/node-$mode.err" | grep -o '[0-9]*$' || echo 0)
    cpu_s=$(echo "($after - $before) / $hz" | bc -l)
    printf 'round %s, %s viewer: node CPU %.2f s over the probe (%s blocks in the run): %.3f ms per block; %s\n' \
        "$round" "$mode" "$cpu_s" "$blocks" "$(echo "$cpu_s * 1000 / $blocks" | bc -l)" \
        "$(grep first_use "$OUT/probe-$mode.json")"
    # Threads by name, ms per block (threads alive at both samples).
    awk -v hz="$hz" -v blocks="$blocks" '
        NR == FNR { t0[$1] = $3; next }
        ($1 in t0) { by[$2] += $3 - t0[$1] }
        END {
            line = "    by thread, ms per block:"
            for (n in by) if (by[n] > 0) line = line sprintf(" %s %.3f", n, by[n] * 1000 / hz / blocks)
            print line
        }' "$OUT/threads-before" "$OUT/threads-after"
    grep -h "live view:" "$OUT/node-$mode.err" || true
}

for round in $(seq "$ROUNDS"); do
    for mode in without with; do
        run "$mode" "$round"
    done
done

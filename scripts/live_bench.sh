#!/usr/bin/env bash
# The live view's cost in the node (issue 17's performance section): the node at its
# defaults (51.2 kHz, 10 ms blocks) driven by `gearnoise probe --latency N`, once without
# a viewer and once with `--live` and the Foxglove test client subscribed to every channel
# (tests/foxglove/client.mjs, installed by `cargo test --release --test live` into
# target/foxglove-client). Prints, per run, the node's CPU time (user + system, all its
# threads) per computed block and the probe's input -> first-output latency.
#
# As root, inside a network namespace of its own (DDS multicast never leaves the machine);
# everything listens on the namespace's loopback only. Not run in CI.
# Usage: scripts/live_bench.sh [STEPS]   (speed steps of `probe --latency`, default 200)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-200}
BIN=target/release/gearnoise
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
hz=$(getconf CLK_TCK)

for mode in without with; do
    live=()
    [ "$mode" = with ] && live=(--live 127.0.0.1:8765)
    # ip netns exec and env exec the node: $! is its pid.
    ip netns exec "$NS" "${ENV[@]}" "$BIN" node "${live[@]}" --record "$OUT/bag-$mode" \
        2> "$OUT/node-$mode.err" &
    node=$!
    sleep 2
    if [ "$mode" = with ]; then
        (cd target/foxglove-client && inns node client.mjs --url ws://127.0.0.1:8765 \
            --out "$OUT/client.json" --timeout-ms 900000 --client full) &
        sleep 2
    fi
    before=$(ticks "$node")
    inns "$BIN" probe --latency "$STEPS" > "$OUT/probe-$mode.json"
    after=$(ticks "$node")
    kill -INT "$node"
    wait "$node" || true
    [ "$mode" = with ] && wait || true
    blocks=$(grep -o 'stopped after [0-9]*' "$OUT/node-$mode.err" | grep -o '[0-9]*$' || echo 0)
    cpu_s=$(echo "($after - $before) / $hz" | bc -l)
    printf '%s viewer: node CPU %.2f s over the probe (%s blocks in the run): %.3f ms per block; %s\n' \
        "$mode" "$cpu_s" "$blocks" "$(echo "$cpu_s * 1000 / $blocks" | bc -l)" \
        "$(grep first_use "$OUT/probe-$mode.json")"
    grep -h "live view:" "$OUT/node-$mode.err" || true
done

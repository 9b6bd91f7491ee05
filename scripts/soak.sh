#!/bin/sh
# Soak run of the node (not run in CI): `gearnoise node --record` with a subscriber and a
# 100 Hz ShaftState publisher for SECONDS (default 3600), inside a network namespace of its
# own (DDS multicast never leaves it). Prints one JSON object: the node's RSS (first and
# last minute, least-squares slope in MB/h, from 1 Hz samples after a warm-up of 300 s or a
# quarter of the run if shorter, and the mean of every minute), blocks
# published vs expected (SECONDS x 100 at 10 ms blocks, +50 while the last input holds for
# node.input_timeout_s), inputs published vs received vs
# recorded (lost inputs), and the bag's size.
#
# usage (as root): scripts/soak.sh [SECONDS] [GEARNOISE]   (GEARNOISE: target/release/gearnoise)
set -eu
SECONDS_RUN=${1:-3600}
BIN=$(realpath "${2:-target/release/gearnoise}")
NS=gn_soak_$$
DIR=$(mktemp -d /tmp/gearnoise-soak.XXXXXX)
ip netns add "$NS"
cleanup() { ip netns pids "$NS" 2>/dev/null | xargs -r kill -KILL; ip netns del "$NS"; }
trap cleanup EXIT
ip -n "$NS" link set lo up
ip -n "$NS" link set lo multicast on
ip -n "$NS" route add 224.0.0.0/4 dev lo
# exec: a background `run` is then the gearnoise process itself (its pid is $!).
run() { exec ip netns exec "$NS" env ROS_DISTRO=jazzy RUST_LOG=warn,rustdds=error "$BIN" "$@"; }
(run node --record "$DIR/bag") > "$DIR/node.out" 2> "$DIR/node.err" &
NODE=$!
sleep 2
(run probe --listen $((SECONDS_RUN + 5))) > "$DIR/listener.out" 2> "$DIR/listener.err" &
LISTENER=$!
(run probe --publish "$SECONDS_RUN" --watch-pid "$NODE") > "$DIR/publisher.out" 2> "$DIR/publisher.err"
wait "$LISTENER"
kill -INT "$NODE"
wait "$NODE"
python3 - "$DIR" "$SECONDS_RUN" <<'PY'
import json, os, re, sys
d, seconds = sys.argv[1], float(sys.argv[2])
pub = [json.loads(l) for l in open(f"{d}/publisher.out")]
rss = next(x["samples"] for x in pub if x["kind"] == "rss_kib")
sent = next(x["count"] for x in pub if x["kind"] == "published")
kinds = {}
for l in open(f"{d}/listener.out"):
    k = json.loads(l)["kind"]
    kinds[k] = kinds.get(k, 0) + 1
err = open(f"{d}/node.err").read()
m = re.search(r"stopped after (\d+) blocks; (\d+) inputs received", err)
blocks, received = (int(m.group(1)), int(m.group(2))) if m else (None, None)
meta = open(f"{d}/bag/metadata.yaml").read()
rec = re.search(r"name: /drive/shaft_state[\s\S]*?message_count: (\d+)", meta)
warm = int(min(300, seconds / 4))
steady = rss[warm:] or rss
n = len(steady)
xs = range(n)
mx, my = (n - 1) / 2, sum(steady) / n
slope = sum((x - mx) * (y - my) for x, y in zip(xs, steady)) / max(sum((x - mx) ** 2 for x in xs), 1)
size = sum(os.path.getsize(f"{d}/bag/{f}") for f in os.listdir(f"{d}/bag"))
print(json.dumps({
    "seconds": seconds,
    "rss_mb_first_minute": round(sum(steady[:60]) / len(steady[:60]) / 1024, 2),
    "rss_mb_last_minute": round(sum(steady[-60:]) / len(steady[-60:]) / 1024, 2),
    "rss_mb_min_max": [round(min(steady) / 1024, 2), round(max(steady) / 1024, 2)],
    "rss_slope_mb_per_hour": round(slope * 3600 / 1024, 3),
    "rss_warm_up_s": warm,
    "rss_mb_per_minute": [round(sum(rss[i:i + 60]) / len(rss[i:i + 60]) / 1024, 2) for i in range(0, len(rss), 60)],
    "blocks_computed": blocks,
    "blocks_expected": int(seconds * 100),
    "vibration_received_by_subscriber": kinds.get("vibration", 0),
    "harmonics_received_by_subscriber": kinds.get("harmonics", 0),
    "inputs_published": sent,
    "inputs_received": received,
    "inputs_recorded": int(rec.group(1)) if rec else None,
    "lost_inputs": sent - received if received is not None else None,
    "bag_bytes": size,
    "dir": d,
}))
PY

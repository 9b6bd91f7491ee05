"""gearnoise (Python) against the gearnoise CLI on the same inputs: equal to
the last bit. Usage: package_equals_cli.py GEARNOISE_BINARY WORKDIR.
Prints a JSON summary; any difference fails with an assertion."""

import json
import math
import os
import subprocess
import sys

import pyarrow.parquet as pq

import gearnoise
from gearnoise import synthetic
from fleet_bags import fleet

binary, work = sys.argv[1], sys.argv[2]


def cli(*args, ok=True):
    out = subprocess.run([binary, *args], capture_output=True, text=True)
    if ok:
        assert out.returncode == 0, (args, out.stderr)
    return out


def cli_json(*args):
    return json.loads(cli(*args).stdout)


def cli_error(*args):
    out = cli(*args, ok=False)
    assert out.returncode == 2, (args, out.returncode, out.stderr)
    line = [l for l in out.stderr.splitlines() if l.startswith("gearnoise: error: ")]
    assert len(line) == 1, out.stderr
    return line[0].removeprefix("gearnoise: error: ")


def same_table(a, b, what):
    assert a.schema.equals(b.schema, check_metadata=True), (what, a.schema, b.schema)
    assert a.equals(b), what
    # Bit for bit, NaN payloads and signed zeros included.
    for name in a.schema.names:
        x, y = a.column(name), b.column(name)
        if str(x.type) == "double":
            assert [None if v is None else v.hex() for v in x.to_pylist()] == [
                None if v is None else v.hex() for v in y.to_pylist()
            ], (what, name)


bags = fleet(os.path.join(work, "fleet"))
checked = {"compare": 0, "compare_replay": 0, "analyze": 0}
for i, bag in enumerate(bags):
    parquet = os.path.join(work, f"cmp-{i}.parquet")
    doc = cli_json("compare", bag, "--measured", synthetic.MEASURED, "--json", "--parquet", parquet)
    assert gearnoise.compare_report(bag, synthetic.MEASURED) == doc, bag
    same_table(gearnoise.compare(bag, synthetic.MEASURED), pq.read_table(parquet), bag)
    checked["compare"] += 1
    if i % 5 == 0:
        # The prediction replayed with the bag's recorded (per-bag) bearing stiffness.
        args = ["--replay", "--revolutions", "8", "--harmonics", "4"]
        doc = cli_json("compare", bag, "--measured", synthetic.MEASURED, *args, "--json", "--parquet", parquet)
        py = gearnoise.compare_report(bag, synthetic.MEASURED, replay=True, revolutions=8, harmonics=4)
        assert py == doc, bag
        table = gearnoise.compare(bag, synthetic.MEASURED, replay=True, revolutions=8, harmonics=4)
        same_table(table, pq.read_table(parquet), bag)
        checked["compare_replay"] += 1
    params = {
        "operating.speed_rpm": 2000.0 + 150.0 * i,
        "operating.torque_nm": [22.6, 45.2, 90.4][i % 3],
        "bearings.pinion.kx_mn_per_m": 18.0 + 1.5 * (i % 7),
    }
    sets = [a for k, v in params.items() for a in ("--set", f"{k}={v!r}")]
    assert gearnoise.analyze(params) == cli_json("analyze", *sets, "--json"), params
    checked["analyze"] += 1

# analyze's table, a sweep (JSON and table), a replay's harmonic table.
p = os.path.join(work, "analyze.parquet")
cli("analyze", "--set", "operating.speed_rpm=4875", "--relative-to", "lti", "--json", "--parquet", p)
same_table(gearnoise.analyze_table({"operating.speed_rpm": 4875}), pq.read_table(p), "analyze")
assert gearnoise.analyze({"operating.speed_rpm": 4875}, relative_to="lti") == cli_json(
    "analyze", "--set", "operating.speed_rpm=4875", "--relative-to", "lti", "--json"
)
over = ["operating.speed_rpm=1000:4000:500", "operating.torque_nm=20:60:20"]
p = os.path.join(work, "sweep.parquet")
doc = cli_json("sweep", "--over", over[0], "--over", over[1], "--json", "--parquet", p)
assert gearnoise.sweep_report(over) == doc
same_table(gearnoise.sweep(over), pq.read_table(p), "sweep")
p = os.path.join(work, "replay.parquet")
cli("replay", bags[3], "-o", os.path.join(work, "replayed-cli"), "--set", "bearings.pinion.kx_mn_per_m=25", "--parquet", p)
summary = gearnoise.replay(bags[3], os.path.join(work, "replayed-py"), ["bearings.pinion.kx_mn_per_m=25"])
same_table(summary["table"], pq.read_table(p), "replay")
assert summary["harmonics"] == summary["table"].column("report").to_pylist()[-1] + 1
assert summary["bag"]["messages"] > 0 and os.path.isdir(summary["bag"]["dir"])
# The replayed bag's HarmonicSpl topic read back: the replay table's numbers.
reports = gearnoise.read_bag(summary["bag"]["dir"], "/gearnoise/harmonics")
assert reports.num_rows == summary["table"].num_rows > 0
for name in reports.schema.names:
    if name != "log_time":
        assert reports.column(name).equals(summary["table"].column(name)), name

# read_bag against the independent MCAP reader (mcap + mcap-ros2-support).
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

mcap_file = [f for f in os.listdir(bags[0]) if f.endswith(".mcap")][0]
with open(os.path.join(bags[0], mcap_file), "rb") as fh:
    blocks = [m for _, _, _, m in make_reader(fh, decoder_factories=[DecoderFactory()]).iter_decoded_messages(topics=["/gearnoise/vibration"])]
table = gearnoise.read_bag(bags[0], "/gearnoise/vibration")
first = table.filter(table.column("block").to_numpy() == 0)
assert first.column("a_px_mps2").to_pylist() == list(blocks[0].accel_px)
assert table.num_rows == sum(len(b.accel_px) for b in blocks)
assert first.column("speed_rpm")[0].as_py() == blocks[0].speed_rpm
measured = gearnoise.read_bag(bags[0], synthetic.MEASURED)
assert measured.num_rows == table.num_rows

# Errors: the CLI's one line, as GearnoiseError (a ValueError).
def raised(f, *a, **k):
    try:
        f(*a, **k)
    except gearnoise.GearnoiseError as e:
        assert isinstance(e, ValueError)
        return str(e)
    raise AssertionError(f"{f.__name__} did not raise")

pairs = [
    (raised(gearnoise.analyze, {"operating.speed_rpm": -5.0}), cli_error("analyze", "--set", "operating.speed_rpm=-5.0")),
    (raised(gearnoise.compare, bags[0], "/rig/nothing:data"), cli_error("compare", bags[0], "--measured", "/rig/nothing:data")),
    (raised(gearnoise.compare, bags[0], synthetic.MEASURED, harmonics=0), cli_error("compare", bags[0], "--measured", synthetic.MEASURED, "--harmonics", "0")),
    (raised(gearnoise.compare, os.path.join(work, "nothing"), synthetic.MEASURED), cli_error("compare", os.path.join(work, "nothing"), "--measured", synthetic.MEASURED)),
    (raised(gearnoise.sweep, "operating.speed_rpm=1:2"), cli_error("sweep", "--over", "operating.speed_rpm=1:2")),
]
for py, rust in pairs:
    assert py == rust, (py, rust)
    assert "\n" not in py

print(json.dumps({"bags": len(bags), "checked": checked, "errors": [p for p, _ in pairs]}))

"""gearnoise.fleet.compare on a Dask LocalCluster (2 worker processes, on
loopback): the same dataset and summary as in-process, error rows for corrupt
bags with the CLI's messages, re-runs skip, and a worker SIGKILLed mid-run is
retried with every bag exactly once. Usage: fleet_cluster.py GEARNOISE_BINARY WORKDIR."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import pyarrow.compute as pc
import pyarrow.dataset as ds

from distributed import Client, LocalCluster

from gearnoise import fleet, synthetic
from fleet_bags import corrupt, fleet as make_fleet

ORDER = ["bag_path", "scope", "segment", "window", "n"]


def dataset(out):
    table = ds.dataset(out, format="parquet", partitioning="hive").to_table()
    return table.sort_by([(c, "ascending") for c in ORDER])


def cli_error(binary, bag):
    out = subprocess.run([binary, "compare", bag, "--measured", synthetic.MEASURED], capture_output=True, text=True)
    assert out.returncode == 2, out
    return out.stderr.strip().splitlines()[-1].removeprefix("gearnoise: error: ")


def check_summary(summary, statuses, everything, bad):
    rows = summary.to_pylist()
    assert [r["bag"] for r in rows] == everything, [r["bag"] for r in rows]
    assert [r["status"] for r in rows] == statuses, [r["status"] for r in rows]
    errors = [r for r in rows if r["status"] == "error"]
    assert [r["bag"] for r in errors] == bad
    for r in errors:
        assert r["error"] == cli_error(BINARY, r["bag"]), (r["error"], cli_error(BINARY, r["bag"]))
    for r in rows[:20]:
        assert r["rig"] == os.path.basename(os.path.dirname(r["bag"]))
        assert os.path.isfile(r["file"]) and f"rig={r['rig']}" in r["file"] and f"date={r['date']}" in r["file"]
    return rows


BINARY = sys.argv[1] if len(sys.argv) > 1 else None


def main(work):
    bags = make_fleet(os.path.join(work, "fleet"), seconds=2.0)
    bad = corrupt(os.path.join(work, "fleet"), bags[0])
    everything = bags + bad
    ok = ["ok"] * 20 + ["error"] * 2
    skipped = ["skipped"] * 20 + ["error"] * 2

    # The reference: in this process, one bag after another.
    reference_out = os.path.join(work, "reference")
    reference = check_summary(fleet.compare(everything, synthetic.MEASURED, out=reference_out, progress=False), ok, everything, bad)
    expected = dataset(reference_out)
    assert pc.count_distinct(expected.column("bag_path")).as_py() == 20
    dates = sorted({r["date"] for r in reference[:20]})
    assert dates == ["2026-03-02", "2026-03-03", "2026-03-04", "2026-03-05", "2026-03-06"], dates

    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    client = Client(cluster)
    try:
        out = os.path.join(work, "dask")
        rows = check_summary(fleet.compare(everything, synthetic.MEASURED, client=client, out=out, progress=True), ok, everything, bad)
        assert [r["rows"] for r in rows] == [r["rows"] for r in reference]
        got = dataset(out)
        assert got.equals(expected), "the cluster's dataset differs from the in-process one"
        # A re-run: every good bag's results exist for the same key; the bad ones are tried again.
        check_summary(fleet.compare(everything, synthetic.MEASURED, client=client, out=out, progress=False), skipped, everything, bad)
        assert dataset(out).equals(expected)

        # A worker SIGKILLed while it holds a task: Dask retries the task on a worker;
        # every bag comes out exactly once.
        killed_out = os.path.join(work, "killed")
        result = {}
        runner = threading.Thread(
            target=lambda: result.update(summary=fleet.compare(everything, synthetic.MEASURED, client=client, out=killed_out, progress=False))
        )
        pids = client.run(os.getpid)
        runner.start()
        victim = None
        deadline = time.time() + 60
        while victim is None and time.time() < deadline:
            busy = [w for w, keys in client.processing().items() if any(str(k).startswith("gearnoise-compare") for k in keys)]
            if busy:
                victim = busy[0]
            else:
                time.sleep(0.005)
        assert victim is not None, "no task ever ran"
        os.kill(pids[victim], signal.SIGKILL)
        runner.join(300)
        assert not runner.is_alive(), "the fleet run did not finish after the kill"
        killed_rows = check_summary(result["summary"], ok, everything, bad)
        after = client.run(os.getpid)
        assert pids[victim] not in after.values(), "the killed worker is still there"
        got = dataset(killed_out)
        for bag in bags:
            files = [f for _, _, fs in os.walk(killed_out) for f in fs if f.startswith(os.path.basename(bag) + "-")]
            assert len(files) == 1, (bag, files)
        assert got.equals(expected), "after the kill the dataset differs"
    finally:
        client.close()
        cluster.close()

    print(json.dumps({"bags": len(everything), "rows": expected.num_rows, "killed_worker": str(victim)}))


if __name__ == "__main__":  # Dask's worker processes import this module again
    main(sys.argv[2])

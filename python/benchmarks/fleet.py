#!/usr/bin/env python3
"""Fleet throughput: bags per second of gearnoise.fleet.compare on a Dask
LocalCluster (loopback) with 1 and 2 worker processes, and the Parquet bytes
per hour of recording. Not a test: it prints figures and judges nothing.

    python python/benchmarks/fleet.py --bags 16 --seconds 10 --out /tmp/fleet-bench
"""

import argparse
import os
import shutil
import time

from distributed import Client, LocalCluster

from gearnoise import fleet, synthetic


def build(root, bags, seconds):
    paths = []
    for i in range(bags):
        path = os.path.join(root, f"rig-{i % 4}", f"run-{i:03d}")
        if not os.path.isdir(path):
            speed = 2000.0 + 100.0 * i
            synthetic.write_bag(
                path,
                [(speed, 45.2, seconds / 2), (speed * 1.3, 90.4, seconds / 2)],
                measured_set={"bearings.pinion.kx_mn_per_m": 25.0 + i % 5},
                gains_db=[(2, 1.0)],
                noise_fraction=0.02,
                seed=i + 1,
                start_ns=(1_772_431_200 + 3_600 * i) * 10**9,
            )
        paths.append(path)
    return paths


def size_of(folder):
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(folder) for f in fs)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bags", type=int, default=16)
    p.add_argument("--seconds", type=float, default=10.0, help="length of each bag, s")
    p.add_argument("--out", default="/tmp/fleet-bench")
    p.add_argument("--repeat", type=int, default=2, help="timed runs per worker count (median quoted)")
    a = p.parse_args()
    bags = build(os.path.join(a.out, "bags"), a.bags, a.seconds)
    print(f"{len(bags)} bags of {a.seconds} s ({size_of(os.path.join(a.out, 'bags'))} bytes of MCAP)")
    # Both clusters stay up and the runs alternate 1, 2, 1, 2, ...: this VM's speed drifts
    # by tens of percent within minutes, so sequential blocks of runs would measure the
    # drift. The figure is the median of the per-round ratios.
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as one, \
         LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as two, \
         Client(one) as c1, Client(two) as c2:
        clients = {1: c1, 2: c2}
        for c in clients.values():
            c.run(lambda: __import__("gearnoise").__version__)  # import on every worker first
        walls = {1: [], 2: []}
        busy = {1: [], 2: []}  # sum of the tasks' own seconds per run
        for r in range(a.repeat):
            for workers, client in clients.items():
                out = os.path.join(a.out, f"results-{workers}-{r}")
                shutil.rmtree(out, ignore_errors=True)
                start = time.perf_counter()
                summary = fleet.compare(bags, synthetic.MEASURED, client=client, out=out, progress=False)
                walls[workers].append(time.perf_counter() - start)
                busy[workers].append(sum(summary.column("seconds").to_pylist()))
                assert summary.column("status").to_pylist() == ["ok"] * len(bags)
    rates = {}
    for workers, runs in walls.items():
        wall = sorted(runs)[len(runs) // 2]
        rates[workers] = len(bags) / wall
        print(f"{workers} worker(s): runs {', '.join(f'{w:.2f}' for w in runs)} s; "
              f"median {wall:.2f} s = {rates[workers]:.2f} bags/s; "
              f"task seconds per bag {sorted(busy[workers])[len(runs) // 2] / len(bags):.3f} s")
    ratios = sorted(w1 / w2 for w1, w2 in zip(walls[1], walls[2]))
    print(f"per-round ratios: {', '.join(f'{x:.2f}' for x in ratios)}; "
          f"median {ratios[len(ratios) // 2]:.2f}x")
    print(f"scaling 1 -> 2 workers: {rates[2] / rates[1]:.2f}x")
    dataset = size_of(os.path.join(a.out, "results-2-0"))
    hours = len(bags) * a.seconds / 3600.0
    print(f"Parquet dataset: {dataset} bytes for {hours:.4f} h of recording = {dataset / hours:.0f} bytes per run-hour")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""A fleet of rig logs on Dask: which gearboxes' measured harmonic 2 drifted
above the prediction?

Runnable as a script (``python examples/fleet.py --out /tmp/fleet``) or cell by
cell in a notebook. It

1. builds a fleet of synthetic bags (gearnoise.synthetic): 3 rigs, one run a
   day each over 8 days; on rig-2 the measured harmonic 2 grows 0.75 dB a day
   (a wearing gearbox), on the others it scatters around the prediction;
2. compares every bag against the prediction on a Dask LocalCluster (two
   worker processes on loopback) with gearnoise.fleet.compare, writing the
   Parquet dataset OUT/results/rig=*/date=*/;
3. reads the dataset back and plots measured − predicted harmonic 2 (dB) of
   each run over time, one line per rig: OUT/harmonic2.png.

Needs the gearnoise package (pip install ./python), dask[distributed] and
matplotlib.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
import pyarrow.compute as pc
import pyarrow.dataset as ds

from gearnoise import fleet, synthetic

DAY_NS = 86_400 * 10**9
START_NS = 1_772_352_000 * 10**9  # 2026-03-01T08:00:00Z


def build_fleet(root, rigs=3, days=8, seconds=1.0):
    """One bag a day per rig under root/rig-R/run-DD; returns their paths."""
    bags = []
    for r in range(rigs):
        for d in range(days):
            path = os.path.join(root, f"rig-{r + 1}", f"run-{d:02d}")
            if os.path.isdir(path):
                bags.append(path)
                continue
            drift = 0.75 * d if r == 1 else 0.3 * ((d * 7 + r * 3) % 5 - 2)
            speed = 2600.0 + 200.0 * r + 50.0 * d
            synthetic.write_bag(
                path,
                [(speed, 45.2, seconds / 2), (speed * 1.25, 90.4, seconds / 2)],
                gains_db=[(2, drift)],
                delay_samples=3,
                noise_fraction=0.02,
                seed=100 * r + d + 1,
                start_ns=START_NS + d * DAY_NS + r * 3_600 * 10**9,
            )
            bags.append(path)
    return bags


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="fleet-example", help="folder for the bags, results and chart")
    parser.add_argument("--days", type=int, default=8, help="runs per rig (one a day)")
    parser.add_argument("--workers", type=int, default=2, help="Dask worker processes")
    args = parser.parse_args()

    bags = build_fleet(os.path.join(args.out, "bags"), days=args.days)
    print(f"{len(bags)} bags under {os.path.join(args.out, 'bags')}")

    from distributed import Client, LocalCluster

    # On loopback only; no dashboard.
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address=None) as cluster, Client(cluster) as client:
        results = os.path.join(args.out, "results")
        summary = fleet.compare(bags, synthetic.MEASURED, client=client, out=results)
    statuses = pc.value_counts(summary.column("status")).to_pylist()
    print("bags:", {s["values"]: s["counts"] for s in statuses})

    table = ds.dataset(results, format="parquet", partitioning="hive").to_table(
        filter=(pc.field("scope") == "run") & (pc.field("n") == 2),
        columns=["rig", "bag_start_time", "difference_db"],
    )
    rows = table.sort_by([("rig", "ascending"), ("bag_start_time", "ascending")]).to_pylist()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for rig in sorted({r["rig"] for r in rows}):
        mine = [r for r in rows if r["rig"] == rig]
        ax.plot([r["bag_start_time"] for r in mine], [r["difference_db"] for r in mine], marker="o", label=rig)
    ax.axhline(0.0, color="grey", linewidth=0.8)
    ax.set_xlabel("run start (UTC)")
    ax.set_ylabel("measured − predicted, harmonic 2 [dB]")
    ax.set_title("Harmonic 2 per run: measured against the prediction")
    ax.legend()
    fig.autofmt_xdate()
    png = os.path.join(args.out, "harmonic2.png")
    fig.savefig(png, dpi=100)
    print(f"wrote {png}")
    for rig in sorted({r["rig"] for r in rows}):
        d = [r["difference_db"] for r in rows if r["rig"] == rig]
        print(f"{rig}: harmonic 2 measured − predicted {d[0]:+.2f} dB → {d[-1]:+.2f} dB")


if __name__ == "__main__":  # Dask's worker processes import this file again
    main()

"""The fleet of the Python package tests: 20 known-answer bags of different
speeds, torques and bearing stiffnesses (gearnoise.synthetic), over 2 rigs and
5 days, and the corrupt bags."""

import os
import shutil

from gearnoise import synthetic

DAY_NS = 86_400 * 10**9
#: 2026-03-02T06:00:00Z
EPOCH_NS = 1_772_431_200 * 10**9


def fleet(root, count=20, seconds=1.0):
    """Writes `count` bags under root/rig-{A,B}/run-NN; returns their paths in order."""
    bags = []
    for i in range(count):
        rig = "rig-A" if i % 2 == 0 else "rig-B"
        path = os.path.join(root, rig, f"run-{i:02d}")
        speed = 2000.0 + 150.0 * i
        torque = [22.6, 45.2, 90.4][i % 3]
        kx = 18.0 + 1.5 * (i % 7)
        synthetic.write_bag(
            path,
            [(speed, torque, seconds / 2), (speed * 1.2, torque * 1.5, seconds / 2)],
            set={"bearings.pinion.kx_mn_per_m": kx},
            measured_set={"bearings.pinion.kx_mn_per_m": kx + 6.0},
            gains_db=[(2, 0.5 * (i % 5) - 1.0)],
            delay_samples=i % 4,
            noise_fraction=0.02,
            seed=i + 1,
            start_ns=EPOCH_NS + (i // 4) * DAY_NS + i * 3_600 * 10**9 // 4,
        )
        bags.append(path)
    return bags


def corrupt(root, good):
    """Two bad bags under root/rig-C: one whose MCAP file is cut in half, one
    whose MCAP file is not MCAP at all. Returns their paths."""
    cut = os.path.join(root, "rig-C", "run-cut")
    shutil.copytree(good, cut)
    for name in os.listdir(cut):
        if name.endswith(".mcap"):
            f = os.path.join(cut, name)
            size = os.path.getsize(f)
            with open(f, "r+b") as fh:
                fh.truncate(size // 2)
    junk = os.path.join(root, "rig-C", "run-junk")
    os.makedirs(junk)
    with open(os.path.join(junk, "run-junk_0.mcap"), "wb") as fh:
        fh.write(b"this is not an MCAP file\n" * 100)
    return [cut, junk]

"""A hostile Cyclone DDS peer of the node (an independent DDS implementation).

Keeps a valid 100 Hz ShaftState stream going (so the node computes blocks) and, on every
input topic of the node (rt/drive/shaft_state, rt/joint_states, rt/gear/surface_profile),
publishes raw payloads that no valid writer sends:

- truncated: a valid message cut by 1-3 bytes and zero-padded back to 4 bytes, with the
  padding announced in the options (as the Cyclone C core does) and without (as this
  package's Python writer does), and cut by 9 bytes (too short to decode);
- oversized: a valid message followed by 1 MB of junk, and a SurfaceProfile whose `kind`
  is a 1 MB string;
- garbage: random bytes behind a CDR_LE header, an unknown header, a bare header;
- a flood of valid ShaftState aiming at 10 kHz for FLOOD_S seconds;
- BIG_N garbage messages of 1 MB each on rt/drive/shaft_state.

It prints `MARK <phase>` lines (then sleeps 1.5 s, so that the caller can measure the
node between phases) and, last, one JSON object: what it sent per category and how many
VibrationBlocks it received in each phase.

usage: cyclone_hostile.py FLOOD_S BIG_N
"""

import json
import random
import sys
import time

from cyclonedds._clayer import ddspy_write
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from gearnoise_idl import Header, JointState, ShaftState, SurfaceProfile, Time, VibrationBlock


def header():
    now = time.time_ns()
    return Header(Time(now // 10**9, now % 10**9), "pinion_shaft")


def pad4(b, announce):
    """Zero-pads to 4 bytes; `announce` puts the count in the options (XTypes 1.3)."""
    pad = (4 - len(b) % 4) % 4
    b = bytearray(b + b"\0" * pad)
    if announce:
        b[3] = pad
    return bytes(b)


def cut_variants(valid):
    """The valid payload cut by 1-3 bytes, padded with and without announcing it, and cut
    by 9 bytes."""
    out = []
    for cut in (1, 2, 3):
        out.append(pad4(valid[:-cut], True))
        out.append(pad4(valid[:-cut], False))
    out.append(pad4(valid[:-9], False))
    return out


def garbage(rng, n):
    return [
        b"\x00\x01\x00\x00" + rng.randbytes(rng.randrange(1, 200)),
        b"\x7f\x7f\x00\x00" + rng.randbytes(16),
        b"\x00\x01\x00\x00",
    ][:n]


class Peer:
    def __init__(self):
        self.dp = DomainParticipant(0)
        best = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1000))
        latched = Qos(
            Policy.Reliability.Reliable(1),
            Policy.Durability.TransientLocal,
            Policy.History.KeepLast(1),
        )
        reliable = Qos(Policy.Reliability.Reliable(1), Policy.History.KeepLast(100))
        self.shaft = DataWriter(self.dp, Topic(self.dp, "rt/drive/shaft_state", ShaftState), qos=best)
        self.joint = DataWriter(self.dp, Topic(self.dp, "rt/joint_states", JointState), qos=best)
        self.profile = DataWriter(
            self.dp, Topic(self.dp, "rt/gear/surface_profile", SurfaceProfile), qos=latched
        )
        self.vib = DataReader(
            self.dp, Topic(self.dp, "rt/gearnoise/vibration", VibrationBlock), qos=reliable
        )
        self.sent = {}
        self.blocks = {}
        self.phase = "start"
        self.next_valid = 0.0

    def raw(self, writer, category, payload):
        ddspy_write(writer._ref, payload)
        self.sent[category] = self.sent.get(category, 0) + 1

    def valid_shaft(self):
        return ShaftState(header(), 3000.0, 45.2).serialize()

    def tick(self):
        """The 100 Hz valid stream, and counting the node's blocks."""
        now = time.time()
        if now >= self.next_valid:
            self.raw(self.shaft, "valid", pad4(self.valid_shaft(), False))
            self.next_valid = now + 0.01
        for s in self.vib.take(N=100):
            if isinstance(s, VibrationBlock):
                self.blocks[self.phase] = self.blocks.get(self.phase, 0) + 1

    def run_for(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            self.tick()
            time.sleep(0.002)

    def mark(self, phase):
        self.phase = phase
        print(f"MARK {phase}", flush=True)
        self.run_for(1.5)


def main():
    flood_s, big_n = float(sys.argv[1]), int(sys.argv[2])
    rng = random.Random(13)
    p = Peer()
    t = time.time()
    while time.time() - t < 10 and (
        p.shaft.get_matched_subscriptions() == [] or p.profile.get_matched_subscriptions() == []
    ):
        time.sleep(0.02)
    p.run_for(2.0)
    p.mark("warm")

    joint = JointState(header(), ["pinion_shaft"], [0.0], [314.159], [45.2]).serialize()
    profile = SurfaceProfile(
        header(), 0, "sinusoidal", 1.0, 1, 0.0, "roll", 0.0, "uniform", 0, [], []
    ).serialize()
    for _ in range(20):
        for b in cut_variants(p.valid_shaft()):
            p.raw(p.shaft, "shaft_truncated", b)
        for b in cut_variants(joint):
            p.raw(p.joint, "joint_truncated", b)
        for b in garbage(rng, 3):
            p.raw(p.shaft, "shaft_garbage", b)
            p.raw(p.joint, "joint_garbage", b)
        p.raw(p.shaft, "shaft_oversized", pad4(p.valid_shaft() + rng.randbytes(1 << 20), False))
        p.run_for(0.05)
    for b in garbage(rng, 3):
        p.raw(p.profile, "profile_garbage", b)
        p.run_for(0.2)
    huge_kind = SurfaceProfile(
        header(), 0, "k" * (1 << 20), 1.0, 1, 0.0, "roll", 0.0, "uniform", 0, [], []
    ).serialize()
    p.raw(p.profile, "profile_oversized", pad4(huge_kind, False))
    p.raw(p.profile, "profile_valid", pad4(profile, False))
    p.mark("malformed")

    # A flood of valid messages aiming at 10 kHz (paced by the clock; one payload per
    # 10 messages, as serialising in Python is the bottleneck).
    start = time.time()
    k = 0
    payload = b""
    while time.time() - start < flood_s:
        if time.time() - start >= k * 1e-4:
            if k % 10 == 0:
                payload = pad4(p.valid_shaft(), False)
            p.raw(p.shaft, "flood", payload)
            k += 1
        elif k % 100 == 0:
            p.tick()
    p.mark("flood")

    for _ in range(big_n):
        p.raw(p.shaft, "big_garbage", b"\x00\x01\x00\x00" + rng.randbytes(1 << 20))
        p.run_for(0.01)
    p.mark("big")
    p.run_for(2.0)
    p.mark("after")
    print(json.dumps({"sent": p.sent, "blocks": p.blocks}), flush=True)


main()

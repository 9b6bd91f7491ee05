"""Cyclone DDS peer of the node (an independent DDS implementation).

Publishes gearnoise_msgs/msg/ShaftState on rt/drive/shaft_state at 100 Hz for
PUBLISH seconds and receives VibrationBlock and HarmonicSpl from
rt/gearnoise/vibration and rt/gearnoise/harmonics with the ROS 2 type names
(gearnoise_msgs::msg::dds_::Type_). Prints one JSON object with what it got.

usage: cyclone_peer.py PUBLISH_S LISTEN_S SPEED_RPM TORQUE_NM
"""

import json
import sys
import time

from cyclonedds.core import Qos, Policy
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from gearnoise_idl import Header, HarmonicSpl, ShaftState, Time, VibrationBlock


def main():
    publish_s, listen_s, speed, torque = (float(a) for a in sys.argv[1:5])
    dp = DomainParticipant(0)
    reliable = Qos(Policy.Reliability.Reliable(1), Policy.History.KeepLast(100))
    writer = DataWriter(dp, Topic(dp, "rt/drive/shaft_state", ShaftState), qos=reliable)
    vib = DataReader(dp, Topic(dp, "rt/gearnoise/vibration", VibrationBlock), qos=reliable)
    harm = DataReader(dp, Topic(dp, "rt/gearnoise/harmonics", HarmonicSpl), qos=reliable)
    # Discovery of the node's reader.
    t = time.time()
    while time.time() - t < 10 and writer.get_matched_subscriptions() == []:
        time.sleep(0.02)
    time.sleep(0.5)
    got = {"vibration": 0, "harmonics": 0, "samples": set(), "speeds": set(), "last_spl_px_db": None}
    start = time.time()
    k = 0
    while time.time() - start < max(publish_s, listen_s):
        el = time.time() - start
        if el < publish_s and el >= k * 0.01:
            now = time.time_ns()
            writer.write(ShaftState(Header(Time(now // 10**9, now % 10**9), "pinion_shaft"), speed, torque))
            k += 1
        for s in vib.take(N=100):
            if isinstance(s, VibrationBlock):
                got["vibration"] += 1
                got["samples"].add(len(s.accel_px))
                got["speeds"].add(s.speed_rpm)
        for s in harm.take(N=100):
            if isinstance(s, HarmonicSpl):
                got["harmonics"] += 1
                got["last_spl_px_db"] = [h.spl_px_db for h in s.harmonics]
        time.sleep(0.002)
    got["samples"] = sorted(got["samples"])
    got["speeds"] = sorted(got["speeds"])
    got["published"] = k
    print(json.dumps(got))


main()

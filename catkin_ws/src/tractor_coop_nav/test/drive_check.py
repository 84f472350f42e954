#!/usr/bin/env python3
"""Checks a navigator + stub ECU run: turn states in order, lateral RMS, CAN traffic per PGN."""
import math
import os
import sys
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from tractor_coop_msgs.msg import TractorState

# The polling helpers shared by the Python checks are in the repository's scripts/lib.
REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts", "lib"))
from check_util import wait_ros as wait_for  # noqa: E402

PGNS = {0xAD00: "GuidanceSystemCommand", 0xFD43: "MachineSelectedSpeedCommand",
        0xAC00: "GuidanceMachineInfo", 0xF022: "MachineSelectedSpeed", 0xFE48: "WheelBasedSpeedDistance"}


def pgn_of(can_id):
    pf = (can_id >> 16) & 0xFF
    pgn = (can_id >> 8) & 0x3FF00
    return pgn if pf < 240 else pgn | ((can_id >> 8) & 0xFF)


class DriveCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states = []      # T_F, consecutive duplicates removed
        self.state = None
        self.sq, self.abs_sum, self.n = 0.0, 0.0, 0
        rospy.Subscriber("/rt1/state", TractorState, self.on_state, queue_size=100)
        rospy.Subscriber("/rt1/ground_truth/pose", PoseStamped, self.on_truth, queue_size=100)
        self.speed_sources = set()  # the navigator's CAN status "speed source" values seen
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)

    def on_diagnostics(self, m):
        for status in m.status:
            values = {kv.key: kv.value for kv in status.values}
            if "speed source" in values:
                with self.lock:
                    self.speed_sources.add(values["speed source"])

    def on_state(self, m):
        with self.lock:
            self.state = m
            if not self.states or self.states[-1] != m.turn_state:
                self.states.append(m.turn_state)

    def on_truth(self, m):
        with self.lock:
            s = self.state
        if s is None or s.turn_state != 0:
            return
        ax, ay, bx, by = s.pass_start.x, s.pass_start.y, s.pass_end.x, s.pass_end.y
        length = math.hypot(bx - ax, by - ay)
        ux, uy = (bx - ax) / length, (by - ay) / length
        px, py = m.pose.position.x - ax, m.pose.position.y - ay
        along = px * ux + py * uy
        if 5.0 < along < length - 1.0:  # straight part, after a run-in, before the turn
            e = ux * py - uy * px
            with self.lock:
                self.sq += e * e
                self.abs_sum += abs(e)
                self.n += 1

    def test_drive(self):
        wait_for(lambda: self.state is not None and self.state.route_done, 200.0,
                 lambda: "the route's end (turn states so far %s)" % self.states, period=0.05)
        with self.lock:
            states, n, sq, abs_sum = list(self.states), self.n, self.sq, self.abs_sum
        # Working, the planned reversing 9-state turn (3 = reverse C->D since w < 2r), working.
        self.assertEqual(states, [0, 1, 2, 3, 5, 6, 7, 8, 9, 0])
        self.assertGreater(n, 100)
        rms, mean_abs = math.sqrt(sq / n), abs_sum / n
        rospy.loginfo("lateral RMS %.4f m, mean |e| %.4f m over %d samples", rms, mean_abs, n)
        self.assertLessEqual(rms, 0.05)
        self.assertLessEqual(mean_abs, 0.03)
        # CAN traffic really flowed: count frames per PGN in the ECU's candump log.
        path = rospy.get_param("~candump_log")
        counts = {}
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) == 3 and "#" in parts[2]:
                    pgn = pgn_of(int(parts[2].split("#")[0], 16))
                    counts[pgn] = counts.get(pgn, 0) + 1
        rospy.loginfo("frames per PGN: %s", {PGNS.get(k, hex(k)): v for k, v in counts.items()})
        for pgn, name in PGNS.items():
            self.assertGreater(counts.get(pgn, 0), 1000, "too few %s frames" % name)
        # The ECU stub sends the machine selected speed: the navigator's speed source in /diagnostics
        # (it may say "none" before the first report).
        with self.lock:
            sources = set(self.speed_sources)
        rospy.loginfo("speed sources in /diagnostics: %s", sorted(sources))
        self.assertIn("machine_selected", sources)
        self.assertLessEqual(sources, {"none", "machine_selected"})


if __name__ == "__main__":
    rospy.init_node("drive_check")
    rostest.rosrun("tractor_coop_nav", "drive_check", DriveCheck)

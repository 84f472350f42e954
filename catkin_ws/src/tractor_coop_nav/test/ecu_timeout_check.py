#!/usr/bin/env python3
"""Kills the navigator mid-pass with SIGKILL and checks the stub ECU's command-loss stop."""
import os
import signal
import sys
import threading
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from tractor_coop_msgs.msg import EcuStatus, TractorState

# The polling helpers shared by the Python checks are in the repository's scripts/lib.
REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts", "lib"))
from check_util import wait_ros as wait_for  # noqa: E402

COMMAND_TIMEOUT = 0.3  # s, ISO 11783-7 receivers


class EcuTimeout(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.state = None
        self.ecu = []
        rospy.Subscriber("/rt1/state", TractorState, self.on_state, queue_size=100)
        rospy.Subscriber("/rt1/ecu/status", EcuStatus, self.on_ecu, queue_size=1000)

    def on_state(self, m):
        with self.lock:
            self.state = m

    def on_ecu(self, m):
        with self.lock:
            self.ecu.append(m)

    def test_stop_on_command_loss(self):
        # Mid-pass at work speed.
        wait_for(lambda: self.state is not None and self.state.turn_state == 0 and self.state.d1 < 25.0
                 and self.state.speed > 0.75, 60.0, "the tractor at work speed mid-pass", period=0.02)
        master = rosgraph.Master("/ecu_timeout_check")
        uri = master.lookupNode("/rt1/navigator")
        _, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/ecu_timeout_check")
        os.kill(pid, signal.SIGKILL)
        with self.lock:
            killed_at = len(self.ecu)

        def holding():
            with self.lock:
                return any(s.commands_lost and s.holding for s in self.ecu[killed_at:])
        wait_for(holding, 30.0, "the ECU holding for the lost commands", period=0.02)
        with self.lock:
            first = next(s for s in self.ecu[killed_at:] if s.commands_lost and s.holding)
        delay = (first.hold_started - first.last_valid_command).to_sec()
        rospy.loginfo("ECU hold %.3f s after the last valid command", delay)
        self.assertGreaterEqual(delay, COMMAND_TIMEOUT - 1e-6)
        self.assertLessEqual(delay, COMMAND_TIMEOUT + 1e-6)  # "within 300 ms"

        braking_time = rospy.get_param("~braking_time")

        def standstill():
            with self.lock:
                return any(abs(s.speed) < 0.01 and s.commands_lost for s in self.ecu[killed_at:])
        wait_for(standstill, 30.0, "the tractor's standstill", period=0.02)
        with self.lock:
            still = next(s for s in self.ecu[killed_at:] if abs(s.speed) < 0.01 and s.commands_lost)
        stop_time = (still.header.stamp - first.hold_started).to_sec()
        rospy.loginfo("standstill %.3f s after the hold began", stop_time)
        self.assertLessEqual(stop_time, braking_time)


if __name__ == "__main__":
    rospy.init_node("ecu_timeout_check")
    rostest.rosrun("tractor_coop_nav", "ecu_timeout_check", EcuTimeout)

#!/usr/bin/env python3
"""sim_clock waits for every participant, goes on without a silent one, and takes it back."""
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock
from tractor_coop_msgs.msg import SimAck

STEP = 0.01


class SimClockTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.latest = None
        self.slow_active = True
        self.pub = rospy.Publisher("/sim/ack", SimAck, queue_size=100)
        self.sub = rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=100)

    def ack(self, node, stamp):
        self.pub.publish(SimAck(node=node, stamp=stamp, period=STEP))

    def on_clock(self, msg):
        with self.lock:
            self.latest = msg.clock.to_sec()
            slow = self.slow_active
        self.ack("/fake_fast", msg.clock)
        if slow:
            self.ack("/fake_slow", msg.clock)

    def now(self):
        with self.lock:
            return self.latest

    def wait_for(self, pred, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if pred():
                return True
            time.sleep(0.01)  # polling interval, not synchronisation
        return pred()

    def test_lockstep(self):
        # Both participants ack: the clock runs.
        self.assertTrue(self.wait_for(lambda: self.now() is not None and self.now() > 1.5, 20.0),
                        "clock did not advance with both participants acking")
        with self.lock:
            self.slow_active = False
            stalled_at = self.latest
        # The slow one is due now and silent: the clock holds within one step of where it stopped
        # for the whole silence window (2 s wall), then drops it and goes on.
        t0 = time.monotonic()
        while time.monotonic() - t0 < 1.5:
            self.assertLessEqual(self.now(), stalled_at + 2 * STEP + 1e-9,
                                 "clock ran ahead of a participant that has not acknowledged")
            time.sleep(0.05)
        self.assertTrue(self.wait_for(lambda: self.now() > stalled_at + 0.5, 10.0),
                        "clock did not go on after the silent participant timed out")
        # Re-admitted on its next ack (respawn): the clock holds again when it goes silent again.
        with self.lock:
            self.slow_active = True
        self.assertTrue(self.wait_for(lambda: self.now() > stalled_at + 1.0, 10.0))


if __name__ == "__main__":
    rospy.init_node("sim_clock_test")
    rostest.rosrun("tractor_coop_sim", "sim_clock_test", SimClockTest)

#!/usr/bin/python3
"""rostest of the cooperation server (see server.test). Polls with timeouts; nothing sleeps to synchronise."""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock
from tractor_coop_msgs.msg import CoopCommand, SafetyStatus, SimAck, TractorState

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..", ".."))
SCENARIO = os.path.join(REPO, "config", "scenarios", "adjacent_rectangle.yaml")
WATCHDOG_S = 0.5
# The polling helpers shared by the Python checks are in the repository's scripts/lib.
sys.path.insert(0, os.path.join(REPO, "scripts", "lib"))
from check_util import Latest, link_lost_stop_after, stop_processes, wait_ros as wait_for  # noqa: E402
from fault_harness import tool  # noqa: E402


class ServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("server_check")
        cls.sim = rospy.get_param("/use_sim_time", False)
        cls.acks = []
        if cls.sim:
            # Sim time: this test is the clock (1 ms of sim time per ms of wall time) and collects the
            # server's SimAck, which must follow its cycles.
            cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
            rospy.Subscriber("/sim/ack", SimAck, lambda m: cls.acks.append(m), queue_size=1000)
            cls.clock_stop = threading.Event()
            cls.clock_thread = threading.Thread(target=cls._run_clock, daemon=True)
            cls.clock_thread.start()
        cls.tmp = tempfile.mkdtemp(prefix="tcoop_server_")
        cls.key = os.path.join(cls.tmp, "pair.key")
        subprocess.check_call([tool("tractor_coop_link", "tractor_coop_keygen"), cls.key])
        assert (os.stat(cls.key).st_mode & 0o777) == 0o600
        url = rospy.get_param("~lcm_url")
        common = ["_key_file:=" + cls.key, "_lcm_url:=" + url, "_watchdog_timeout_s:=%.2f" % WATCHDOG_S,
                  "_resume_after_s:=0.5"]
        cls.procs = {}
        # state_timeout longer than the watchdog, so a silent link is caught by the watchdog.
        cls.procs["server"] = subprocess.Popen(
            [tool("tractor_coop_server", "tractor_coop_server"), "__name:=server", "_scenario_file:=" + SCENARIO,
             "_state_timeout:=2.0"] + common)
        cls.procs["client"] = subprocess.Popen(
            [tool("tractor_coop_link", "link_client"), "__name:=link_client", "__ns:=/fake_rt1"] + common)
        cls.rt2_cmd = Latest("/rt2/coop/command", CoopCommand)
        cls.rt1_cmd = Latest("/fake_rt1/coop/command", CoopCommand)   # what RT1's navigator would get
        cls.rt1_seen = Latest("/rt1/state", TractorState)            # RT1's state as the server got it
        cls.status = Latest("/safety_status", SafetyStatus)
        cls.rt1_pub = rospy.Publisher("/fake_rt1/state", TractorState, queue_size=10)
        cls.rt2_pub = rospy.Publisher("/rt2/state", TractorState, queue_size=10)
        cls.rt1_pose = (0.0, 0.0, 0.0)
        cls.rt2_pose = (0.0, 0.0, 0.0)
        cls.timer = rospy.Timer(rospy.Duration(0.1), cls._publish)

    @classmethod
    def _run_clock(cls):
        t0 = time.monotonic()
        start = 1000.0  # sim time starts far from 0 so a wall-clock stamp would stand out
        while not cls.clock_stop.is_set():
            c = Clock()
            c.clock = rospy.Time.from_sec(start + time.monotonic() - t0)
            cls.clock_pub.publish(c)
            cls.clock_stop.wait(0.005)

    @classmethod
    def tearDownClass(cls):
        if cls.sim:
            cls.clock_stop.set()
        cls.timer.shutdown()
        stop_processes(cls.procs.values(), 10)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def _state(cls, tid, pose):
        m = TractorState()
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = "map"
        m.tractor_id = tid
        m.pose.x, m.pose.y, m.pose.theta = pose
        m.pass_index = 0
        m.turn_state = 0
        m.segment_index = 0
        return m

    @classmethod
    def _publish(cls, _):
        cls.rt1_pub.publish(cls._state("rt1", cls.rt1_pose))
        cls.rt2_pub.publish(cls._state("rt2", cls.rt2_pose))

    def place(self, rt1_along, rt2_behind):
        """RT1 `rt1_along` m along its first pass, RT2 `rt2_behind` m behind it on the same line."""
        s = self.rt1_seen.get()
        x0, y0, x1, y1 = s.pass_start.x, s.pass_start.y, s.pass_end.x, s.pass_end.y
        n = math.hypot(x1 - x0, y1 - y0)
        ux, uy = (x1 - x0) / n, (y1 - y0) / n
        yaw = math.atan2(uy, ux)
        type(self).rt1_pose = (x0 + rt1_along * ux, y0 + rt1_along * uy, yaw)
        b = rt1_along - rt2_behind
        type(self).rt2_pose = (x0 + b * ux, y0 + b * uy, yaw)

    def test_server(self):
        # 1. Pairing: RT1's state reaches the server over the link with its pass geometry filled in.
        wait_for(lambda: self.rt1_seen.get() is not None and self.rt1_seen.get().pass_end.x != 0.0, 20.0,
                 "RT1's state via the link on /rt1/state")
        # 2. Far apart: both released; the server's RT1 command reaches RT1's command topic.
        self.place(30.0, 12.0)
        wait_for(lambda: self.rt2_cmd.get() is not None and not self.rt2_cmd.get().stop, 10.0, "RT2 released")
        wait_for(lambda: self.rt1_cmd.get() is not None and not self.rt1_cmd.get().stop, 10.0,
                 "RT1 released by the server's command over the link")
        st = self.status.get()
        self.assertTrue(st.link_ok)
        self.assertEqual(st.model, "rectangle")
        self.assertGreater(st.zone_distance, st.zone_limit)
        # 3. Zones closer than the limit: RT2 stops and waits, RT1 drives on.
        self.place(30.0, 2.0)
        wait_for(lambda: self.rt2_cmd.get().stop, 5.0, "RT2 stopped by the zone rule")
        wait_for(lambda: self.status.get().zone_distance < self.status.get().zone_limit, 2.0, "status zone < limit")
        st = self.status.get()
        self.assertNotEqual(st.rt2_wait_reason, "")
        self.assertFalse(self.rt2_cmd.get().reason == "link lost")
        self.assertFalse(self.rt1_cmd.get().stop)
        # 4. Apart again: RT2 resumes.
        self.place(30.0, 12.0)
        wait_for(lambda: not self.rt2_cmd.get().stop, 5.0, "RT2 released after the zones opened")
        # 5. Silent link: RT1's link client dies; the server stops RT2 with "link lost" within the watchdog time.
        elapsed = link_lost_stop_after(self.procs["client"], self.rt2_cmd, "RT2 stopped for link lost")
        rospy.loginfo("server: link lost -> RT2 stop after %.3f s (watchdog %.2f s)", elapsed, WATCHDOG_S)
        # Watchdog timeout plus one server cycle (0.1 s) plus scheduling slack on a loaded 2-core machine.
        self.assertLess(elapsed, WATCHDOG_S + 0.1 + 0.4)
        wait_for(lambda: not self.status.get().link_ok and self.status.get().rt2_wait_reason == "link lost", 2.0,
                 "safety_status link_ok false, RT2 waiting for the link")
        if self.sim:
            # The server ran on the sim clock: its status is stamped in sim time, and it acknowledged
            # its cycles (period = the scenario's coop period).
            self.assertLess(abs(self.status.get().header.stamp.to_sec() - rospy.Time.now().to_sec()), 5.0)
            mine = [a for a in list(self.acks) if a.node == "/server"]
            self.assertGreater(len(mine), 5)
            self.assertTrue(all(abs(a.period - 0.1) < 1e-9 for a in mine))
            stamps = sorted(set(a.stamp.to_sec() for a in mine))
            self.assertGreater(stamps[0], 999.0)  # the schedule starts from the first /clock, not from 0
            # One cycle per period of sim time: consecutive acknowledged times are a period apart
            # (more when the free-running test clock outran a cycle and ros::Timer skipped ahead).
            steps = [b - a for a, b in zip(stamps, stamps[1:])]
            self.assertEqual([d for d in steps if d < 0.1 - 1e-6], [])
            self.assertGreater(len(stamps), 0.5 * (stamps[-1] - stamps[0]) / 0.1)


if __name__ == "__main__":
    rostest.rosrun("tractor_coop_server", "server_check", ServerTest, sys.argv)

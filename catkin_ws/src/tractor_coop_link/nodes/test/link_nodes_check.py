#!/usr/bin/python3
"""rostest of link_client and link_relay on one roscore (see link_nodes.test). Polls with timeouts."""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import String
from tractor_coop_msgs.msg import (CoopCommand, EmergencyStop, EmergencyStopResume, EmergencyStopState,
                                   TractorState)

# The polling helpers shared by the Python checks are in the repository's scripts/lib.
REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts", "lib"))
from check_util import Latest, link_lost_stop_after, stop_processes, wait_ros as wait_for  # noqa: E402
from fault_harness import tool  # noqa: E402

WATCHDOG_S = 0.5


def values(diag):
    return {kv.key: kv.value for kv in diag.status[0].values} if diag and diag.status else {}


class LinkNodesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("link_nodes_check")
        cls.tmp = tempfile.mkdtemp(prefix="tcoop_link_nodes_")
        cls.key = os.path.join(cls.tmp, "pair.key")
        subprocess.check_call([tool("tractor_coop_link", "tractor_coop_keygen"), cls.key])
        link = ["_key_file:=" + cls.key, "_lcm_url:=" + rospy.get_param("~lcm_url"),
                "_watchdog_timeout_s:=%.2f" % WATCHDOG_S, "_resume_after_s:=0.5", "_diagnostics_period:=0.2"]
        cls.procs = {
            "client": subprocess.Popen([tool("tractor_coop_link", "link_client"), "__ns:=/rt1"] + link),
            "relay": subprocess.Popen([tool("tractor_coop_link", "link_relay"), "__ns:=/rt2"] + link),
        }
        cls.rt1_cmd = Latest("/rt1/coop/command", CoopCommand)
        cls.rt2_cmd = Latest("/rt2/coop/command", CoopCommand)
        cls.rt1_at_rt2 = Latest("/rt2/rt1/state", TractorState)
        cls.rt2_at_rt1 = Latest("/rt1/peer/state", TractorState)
        cls.rt1_link = Latest("/rt1/link_state", String)
        cls.rt2_link = Latest("/rt2/link_state", String)
        cls.rt1_diag = Latest("/rt1/diagnostics", DiagnosticArray)
        cls.rt1_estop = Latest("/rt1/estop", EmergencyStop)
        cls.rt1_resume = Latest("/rt1/estop_resume", EmergencyStopResume)
        cls.rt2_estop = Latest("/rt2/estop", EmergencyStop)
        cls.rt2_resume = Latest("/rt2/estop_resume", EmergencyStopResume)
        # The navigators' latches, as each navigator reports it (latched topic, like the navigator's).
        cls.rt1_latch_pub = rospy.Publisher("/rt1/estop_state", EmergencyStopState, queue_size=1, latch=True)
        cls.rt2_latch_pub = rospy.Publisher("/rt2/estop_state", EmergencyStopState, queue_size=1, latch=True)
        cls.rt1_pub = rospy.Publisher("/rt1/state", TractorState, queue_size=10)
        cls.rt2_pub = rospy.Publisher("/rt2/state", TractorState, queue_size=10)
        cls.cmd_pub = rospy.Publisher("/rt2/rt1/coop/command", CoopCommand, queue_size=10)
        cls.count = 0
        cls.command = CoopCommand(tractor_id="rt1", stop=False, speed_setpoint=0.6, speed_limit=0.9)
        cls.timer = rospy.Timer(rospy.Duration(0.1), cls._tick)

    @classmethod
    def tearDownClass(cls):
        cls.timer.shutdown()
        stop_processes(cls.procs.values(), 10)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def _tick(cls, _):
        cls.count += 1
        for pub, tid, x in ((cls.rt1_pub, "rt1", cls.count), (cls.rt2_pub, "rt2", 1000 + cls.count)):
            s = TractorState(tractor_id=tid)
            s.header.stamp = rospy.Time.now()
            s.pose.x, s.pose.y, s.pose.theta = float(x), -2.5, 0.25
            s.speed, s.pass_index, s.turn_state, s.d1 = -0.3, 2, 7, 4.5
            pub.publish(s)
        c = cls.command
        c.header.stamp = rospy.Time.now()
        cls.cmd_pub.publish(c)

    def _latch_crossed(self, peer_state, what):
        """Waits until the peer has sent a state (or command) after a latch change: by a state stamped
        0.3 s later (three 10 Hz cycles), the sender had taken the latch into its flags. A resume given
        before the peer's engaged flag arrived would be followed by that flag: an engage (edges, not
        levels; docs/faults.md)."""
        since = rospy.Time.now() + rospy.Duration(0.3)
        wait_for(lambda: peer_state.get() is not None and peer_state.get().header.stamp >= since, 5.0, what)

    def test_link_nodes(self):
        # Held until paired: both sides tell their own tractor to stop.
        wait_for(lambda: self.rt1_cmd.get() is not None and self.rt2_cmd.get() is not None, 10.0, "first commands")
        self.assertTrue(self.rt1_cmd.get().stop)
        self.assertTrue(self.rt2_cmd.get().stop)
        self.assertTrue(self.rt2_cmd.get().reason.startswith("link lost"))
        # Paired and healthy: state both ways, RT2's command reaches RT1 with its fields.
        wait_for(lambda: self.rt1_link.get() and self.rt1_link.get().data == "healthy" and
                 self.rt2_link.get() and self.rt2_link.get().data == "healthy", 15.0, "both healthy")
        wait_for(lambda: self.rt1_cmd.get() and not self.rt1_cmd.get().stop, 5.0, "RT1 released")
        c = self.rt1_cmd.get()
        self.assertEqual(c.speed_setpoint, 0.6)
        self.assertEqual(c.speed_limit, 0.9)
        self.assertEqual(c.reason, "")
        wait_for(lambda: self.rt2_cmd.get() and not self.rt2_cmd.get().stop, 5.0, "RT2 released")
        wait_for(lambda: self.rt1_at_rt2.get() is not None and self.rt2_at_rt1.get() is not None, 5.0, "states")
        s = self.rt1_at_rt2.get()
        self.assertEqual(s.tractor_id, "rt1")
        self.assertTrue(0 < s.pose.x < 1000 and float(s.pose.x).is_integer())
        self.assertEqual((s.pose.y, s.pose.theta, s.speed, s.pass_index, s.turn_state, s.d1),
                         (-2.5, 0.25, -0.3, 2, 7, 4.5))
        self.assertGreater(self.rt2_at_rt1.get().pose.x, 1000)
        # The server's stop and its reason cross the link.
        type(self).command = CoopCommand(tractor_id="rt1", stop=True, speed_setpoint=float("nan"),
                                         speed_limit=float("inf"), reason="zone distance 0.31 m < 0.50 m")
        wait_for(lambda: self.rt1_cmd.get().stop, 5.0, "RT1 stopped by the peer's command")
        c = self.rt1_cmd.get()
        self.assertEqual(c.reason, "zone distance 0.31 m < 0.50 m")
        self.assertTrue(math.isnan(c.speed_setpoint))
        self.assertTrue(math.isinf(c.speed_limit))
        type(self).command = CoopCommand(tractor_id="rt1", stop=False, speed_setpoint=0.6, speed_limit=0.9)
        wait_for(lambda: not self.rt1_cmd.get().stop, 5.0, "RT1 released again")
        # Diagnostics: healthy, latency measured, drop counters present.
        wait_for(lambda: values(self.rt1_diag.get()).get("rtt_samples", "0") != "0", 5.0, "RTT samples")
        d = self.rt1_diag.get()
        self.assertEqual(d.status[0].level, DiagnosticStatus.OK)
        v = values(d)
        for k in ("dropped_bad_tag", "dropped_replayed", "dropped_unproven_boot", "rx_rate_hz", "rtt_mean_s",
                  "latency_one_way_est_s", "send_failures"):
            self.assertIn(k, v)
        rospy.loginfo("link nodes: rtt mean %.3f ms, max %.3f ms", 1e3 * float(v["rtt_mean_s"]), 1e3 * float(v["rtt_max_s"]))
        # Emergency stops cross the link both ways (docs/faults.md). This test plays both navigators: each
        # latch is published on estop_state as the navigator would, on its own stop or the relayed one.
        # RT2's latch -> link_relay's command bits -> link_client publishes RT1's e-stop; RT2's resume ->
        # RT1's resume (a resume only acts on a side that is engaged); then the other way round.
        self.rt2_latch_pub.publish(EmergencyStopState(engaged=True, source="operator", engagements=1))
        wait_for(lambda: self.rt1_estop.get() is not None, 5.0, "RT2's e-stop relayed to RT1 by link_relay")
        self.assertEqual(self.rt1_estop.get().source, "link rt2")
        self.rt1_latch_pub.publish(EmergencyStopState(engaged=True, source="link rt2", engagements=1))
        self._latch_crossed(self.rt1_at_rt2, "RT1's engaged latch at link_relay")
        self.rt2_latch_pub.publish(EmergencyStopState(engaged=False, engagements=1, resumes=1))
        wait_for(lambda: self.rt1_resume.get() is not None, 5.0, "RT2's resume relayed to RT1 by link_relay")
        self.assertEqual(self.rt1_resume.get().source, "link rt2")
        self.rt1_latch_pub.publish(EmergencyStopState(engaged=False, engagements=1, resumes=1))
        self._latch_crossed(self.rt1_at_rt2, "RT1's released latch at link_relay")
        self.assertIsNone(self.rt2_estop.get(), "RT2 e-stopped by its own stop coming back")
        self.rt1_latch_pub.publish(EmergencyStopState(engaged=True, source="operator", engagements=2, resumes=1))
        wait_for(lambda: self.rt2_estop.get() is not None, 5.0, "RT1's e-stop relayed to RT2 by link_relay")
        self.assertEqual(self.rt2_estop.get().source, "link rt1")
        self.rt2_latch_pub.publish(EmergencyStopState(engaged=True, source="link rt1", engagements=2, resumes=1))
        self._latch_crossed(self.rt2_at_rt1, "RT2's engaged latch at link_client")
        self.rt1_latch_pub.publish(EmergencyStopState(engaged=False, engagements=2, resumes=2))
        wait_for(lambda: self.rt2_resume.get() is not None, 5.0, "RT1's resume relayed to RT2 by link_relay")
        self.assertEqual(self.rt2_resume.get().source, "link rt1")
        self.rt2_latch_pub.publish(EmergencyStopState(engaged=False, engagements=2, resumes=2))
        # The relay dies: RT1's client stops RT1 with "link lost" within the watchdog time.
        took = link_lost_stop_after(self.procs["relay"], self.rt1_cmd, "RT1 stopped for link lost")
        rospy.loginfo("link nodes: peer gone -> RT1 stop after %.3f s (watchdog %.2f s)", took, WATCHDOG_S)
        self.assertLess(took, WATCHDOG_S + 0.4)  # + scheduling slack on a loaded 2-core machine
        wait_for(lambda: self.rt1_link.get().data == "lost", 2.0, "link_state lost")
        wait_for(lambda: self.rt1_diag.get().status[0].level == DiagnosticStatus.ERROR, 2.0, "diagnostics ERROR")


if __name__ == "__main__":
    rostest.rosrun("tractor_coop_link", "link_nodes_check", LinkNodesTest, sys.argv)

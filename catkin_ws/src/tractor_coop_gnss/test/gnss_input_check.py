#!/usr/bin/env python3
"""rostest driver of gnss_input: plays NavSatFix + Imu and checks gnss/pose, gnss/degraded, /diagnostics."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus
from std_msgs.msg import Bool
from tractor_coop_msgs.msg import SimAck

# config/field/datum.yaml
LAT, LON, ALT = 43.0735100, 141.3383200, 42.5


class GnssInputCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.poses, self.degraded, self.diag = [], [], []
        rospy.Subscriber("gnss/pose", PoseStamped, lambda m: self._add(self.poses, m))
        rospy.Subscriber("gnss/degraded", Bool, lambda m: self._add(self.degraded, m.data))
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: self._add(self.diag, m))
        self.acks = []  # field operation (no sim clock): gnss_input must not acknowledge anything
        rospy.Subscriber("/sim/ack", SimAck, lambda m: self._add(self.acks, m))
        self.fix_pub = rospy.Publisher("gnss/fix", NavSatFix, queue_size=10)
        self.imu_pub = rospy.Publisher("imu/data", Imu, queue_size=10)
        self.map_yaw = math.radians(rospy.get_param("~map_yaw_deg"))
        self.ax, self.az = rospy.get_param("~antenna_x"), rospy.get_param("~antenna_z")
        self.recover = rospy.get_param("~recover_epochs")
        deadline = rospy.Time.now() + rospy.Duration(20)
        while (self.fix_pub.get_num_connections() == 0 or self.imu_pub.get_num_connections() == 0) and \
                rospy.Time.now() < deadline:
            rospy.sleep(0.05)  # polling for the subscriber to connect

    def _add(self, where, item):
        with self.lock:
            where.append(item)

    def _epoch(self, status, lat=LAT, lon=LON):
        """One receiver epoch: IMU (tractor heading along the rows) then the fix, both stamped now."""
        now = rospy.Time.now()
        imu = Imu()
        imu.header.stamp = now
        imu.orientation.z = math.sin(self.map_yaw / 2.0)  # ENU yaw = map_yaw: heading along map +x
        imu.orientation.w = math.cos(self.map_yaw / 2.0)
        self.imu_pub.publish(imu)
        fix = NavSatFix()
        fix.header.stamp = now
        fix.status.status = status
        fix.latitude, fix.longitude, fix.altitude = lat, lon, ALT
        fix.position_covariance_type = NavSatFix.COVARIANCE_TYPE_UNKNOWN
        self.fix_pub.publish(fix)
        rospy.sleep(0.1)  # 10 Hz receiver pacing (not synchronisation: results are polled below)

    def _wait(self, cond, timeout=10.0):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline:
            with self.lock:
                if cond():
                    return True
            rospy.sleep(0.05)
        with self.lock:
            return cond()

    def test_pose_degradation_and_recovery(self):
        for _ in range(self.recover + 5):
            self._epoch(NavSatStatus.STATUS_GBAS_FIX)
        self.assertTrue(self._wait(lambda: len(self.poses) > 0), "no gnss/pose after %d RTK fixes" % (self.recover + 5))
        with self.lock:
            p = self.poses[-1]
            n_good = len(self.poses)
        # Antenna at the datum (map origin), heading along +x: base_link is the offset behind and below.
        self.assertEqual(p.header.frame_id, "map")
        self.assertAlmostEqual(p.pose.position.x, -self.ax, delta=1e-3)
        self.assertAlmostEqual(p.pose.position.y, 0.0, delta=1e-3)
        self.assertAlmostEqual(p.pose.position.z, -self.az, delta=1e-3)
        yaw = 2.0 * math.atan2(p.pose.orientation.z, p.pose.orientation.w)
        self.assertAlmostEqual(yaw, 0.0, delta=1e-6)
        self.assertLessEqual(n_good, 5 + 1, "poses published before recover_epochs good fixes")
        self.assertTrue(self._wait(lambda: self.degraded and self.degraded[-1] is False), "gnss/degraded not false")

        # RTK lost (float): degraded, and no pose while it lasts.
        for _ in range(5):
            self._epoch(NavSatStatus.STATUS_SBAS_FIX)
        self.assertTrue(self._wait(lambda: self.degraded[-1] is True), "gnss/degraded not raised on RTK loss")
        with self.lock:
            n_lost = len(self.poses)
        for _ in range(3):
            self._epoch(NavSatStatus.STATUS_SBAS_FIX)
        rospy.sleep(0.3)
        with self.lock:
            self.assertEqual(len(self.poses), n_lost, "pose published while degraded")

        # A 5 m jump with RTK status: degraded too (0.00005 deg of latitude is 5.6 m).
        for _ in range(self.recover):
            self._epoch(NavSatStatus.STATUS_GBAS_FIX)
        self.assertTrue(self._wait(lambda: self.degraded[-1] is False), "not recovered after the fix returned")
        self._epoch(NavSatStatus.STATUS_GBAS_FIX, lat=LAT + 0.00005)
        self.assertTrue(self._wait(lambda: self.degraded[-1] is True), "a 5.6 m jump was not flagged")

        self.assertTrue(self._wait(lambda: any(s.name.endswith("GNSS") for a in self.diag for s in a.status)),
                        "no GNSS status on /diagnostics")
        with self.lock:
            self.assertEqual(self.acks, [], "gnss_input acknowledged on /sim/ack without a sim clock")


if __name__ == "__main__":
    rospy.init_node("gnss_input_check")
    rostest.rosrun("tractor_coop_gnss", "gnss_input_check", GnssInputCheck)

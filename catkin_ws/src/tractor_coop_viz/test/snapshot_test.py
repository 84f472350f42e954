#!/usr/bin/python3
"""rostest: pictures of the running simulation (sim_pair.launch, short job) written by its coop_snapshot
node, one mid-turn (RT1 at T_F 5 of its headland turn) and one at sim time 30 s. The test records both
tractors' states itself and checks each picture by colour against the poses the tractors reported at
the picture's stamp (both body colours in their image regions, both zone outlines, not blank or grey).
Two controls show the check can fail: an all-grey picture, and the real picture with the tractors
placed 30 m away."""
import bisect
import json
import os
import shutil
import sys
import threading
import time
import unittest

import rospy
import rostest
from PIL import Image
from tractor_coop_msgs.msg import TractorState

PKG_DIR = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
REPO = os.path.abspath(os.path.join(PKG_DIR, "..", "..", ".."))
CONFIG = os.path.join(REPO, "config")
sys.path.insert(0, os.path.join(PKG_DIR, "scripts"))
import check_snapshot  # noqa: E402

NAMES = ("turn_rt1_01", "t00030.00")


class StateLog:
    """Every state of each tractor, by stamp."""

    def __init__(self, ids):
        self.lock = threading.Lock()
        self.stamps = {i: [] for i in ids}
        self.states = {i: [] for i in ids}
        self.subs = [rospy.Subscriber(i + "/state", TractorState, self.add, i, queue_size=1000) for i in ids]

    def add(self, msg, tid):
        with self.lock:
            self.stamps[tid].append(msg.header.stamp.to_sec())
            self.states[tid].append(msg)

    def first(self, tid, pred):
        with self.lock:
            return next((s for s in self.states[tid] if pred(s)), None)

    def nearest(self, tid, t):
        with self.lock:
            s = self.stamps[tid]
            k = bisect.bisect_left(s, t)
            best = min((j for j in (k - 1, k) if 0 <= j < len(s)), key=lambda j: abs(s[j] - t), default=None)
            return None if best is None else self.states[tid][best]


class SnapshotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("snapshot_test")
        cls.dir = rospy.get_param("~snapshot_dir")
        cls.log = StateLog(["rt1", "rt2"])
        deadline = time.monotonic() + rospy.get_param("~wait_timeout", 150.0)
        paths = [os.path.join(cls.dir, n + ".json") for n in NAMES]
        # Pictures of this run only: files left in the folder by an earlier run are older than this
        # test (the tool renames each JSON into place after its PNG, so a fresh JSON means both are whole).
        started = time.time() - 1.0

        def fresh(p):
            return os.path.exists(p) and os.stat(p).st_mtime >= started

        while time.monotonic() < deadline and not all(fresh(p) for p in paths):
            time.sleep(0.2)  # polling for the files, with a deadline
        cls.meta = {}
        for n, p in zip(NAMES, paths):
            if fresh(p):
                with open(p) as f:
                    cls.meta[n] = json.load(f)
        keep = os.environ.get("ROS_TEST_RESULTS_DIR")
        for n in NAMES:  # kept beside the results for a human to look at
            png = os.path.join(cls.dir, n + ".png")
            if keep and os.path.exists(png):
                shutil.copy(png, os.path.join(keep, "snapshot_test_" + n + ".png"))

    def sidecar_from_states(self, name, dy=0.0):
        """The picture's sidecar with the tractors placed where their own state topics put them at the
        picture's stamp (the test's record, not the tool's tf)."""
        meta = json.loads(json.dumps(self.meta[name]))
        for tid in ("rt1", "rt2"):
            s = self.log.nearest(tid, meta["stamp"])
            self.assertIsNotNone(s, "no %s/state recorded" % tid)
            self.assertLess(abs(s.header.stamp.to_sec() - meta["stamp"]), 0.11, "no %s state near the stamp" % tid)
            meta["tractors"][tid].update(x=s.pose.x, y=s.pose.y + dy, yaw=s.pose.theta)
        path = os.path.join(self.dir, "%s_states%s.json" % (name, "_moved" if dy else ""))
        with open(path, "w") as f:
            json.dump(meta, f)
        return path

    def check_picture(self, name):
        self.assertIn(name, self.meta, "no snapshot %s in %s" % (name, self.dir))
        png = os.path.join(self.dir, name + ".png")
        results = check_snapshot.check(png, CONFIG, sidecar=self.sidecar_from_states(name))
        names = [n for n, _, _ in results]
        for want in ("not blank", "not all grey", "rt1 colour on rt1", "rt2 colour on rt2", "rt1 zone outline",
                     "rt2 zone outline"):
            self.assertIn(want, names)
        failed = [(n, d) for n, ok, d in results if not ok]
        self.assertEqual(failed, [], results)

    def test_mid_turn_picture_is_of_rt1_mid_turn(self):
        self.assertIn("turn_rt1_01", self.meta)
        m = self.meta["turn_rt1_01"]
        self.assertEqual((m["event"], m["turn"], m["turn_tractor"]), ("turn", 1, "rt1"))
        rt1 = self.log.nearest("rt1", m["stamp"])
        self.assertLess(abs(rt1.header.stamp.to_sec() - m["stamp"]), 0.11)
        self.assertGreaterEqual(rt1.turn_state, 5)  # mid-turn of the 9 states
        # Of the moment RT1 first reported T_F >= 5 (within the markers' lag behind the states).
        first = self.log.first("rt1", lambda s: s.segment_index == 1 and s.turn_state >= 5)
        self.assertIsNotNone(first)
        self.assertGreaterEqual(m["stamp"], first.header.stamp.to_sec() - 1e-6)
        self.assertLess(m["stamp"], first.header.stamp.to_sec() + 3.0)
        self.assertEqual(rt1.segment_index, 1)  # the first (and only) headland turn
        self.assertEqual(m["tractors"]["rt1"]["turn_state"], rt1.turn_state)
        rt2 = self.log.nearest("rt2", m["stamp"])
        self.assertEqual(m["tractors"]["rt2"]["turn_state"], rt2.turn_state)
        # The tool drew the scene at the stamp (its tf), where the state topics put the tractors.
        for tid, s in (("rt1", rt1), ("rt2", rt2)):
            self.assertAlmostEqual(m["tractors"][tid]["x"], s.pose.x, delta=0.05)
            self.assertAlmostEqual(m["tractors"][tid]["y"], s.pose.y, delta=0.05)
        self.assertIn("safety", m)
        self.assertAlmostEqual(m["markers_stamp"], m["stamp"], places=3)  # the markers of that moment

    def test_mid_turn_picture_shows_both_tractors_and_their_zones(self):
        self.check_picture("turn_rt1_01")

    def test_picture_at_sim_time_30_s(self):
        self.assertIn("t00030.00", self.meta)
        self.assertAlmostEqual(self.meta["t00030.00"]["stamp"], 30.0, places=3)
        self.check_picture("t00030.00")

    def test_check_fails_on_an_all_grey_picture(self):
        self.assertIn("turn_rt1_01", self.meta)
        png = os.path.join(self.dir, "turn_rt1_01.png")
        grey = os.path.join(self.dir, "grey.png")
        Image.new("RGB", Image.open(png).size, (48, 48, 48)).save(grey)
        failed = {n for n, ok, _ in check_snapshot.check(grey, CONFIG, sidecar=self.sidecar_from_states("turn_rt1_01"))
                  if not ok}
        self.assertTrue({"not blank", "not all grey", "rt1 colour on rt1", "rt2 zone outline"} <= failed, failed)

    def test_check_fails_when_the_tractors_are_elsewhere(self):
        self.assertIn("turn_rt1_01", self.meta)
        png = os.path.join(self.dir, "turn_rt1_01.png")
        moved = self.sidecar_from_states("turn_rt1_01", dy=30.0)
        failed = {n for n, ok, _ in check_snapshot.check(png, CONFIG, sidecar=moved) if not ok}
        self.assertTrue({"rt1 colour on rt1", "rt2 colour on rt2", "rt1 zone outline", "rt2 zone outline"} <= failed, failed)


if __name__ == "__main__":
    rostest.rosrun("tractor_coop_viz", "snapshot_test", SnapshotTest)

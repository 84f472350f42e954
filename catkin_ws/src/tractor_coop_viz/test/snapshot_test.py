#!/usr/bin/python3
"""rostest: renders the held demo (route playback held halfway through RT1's first headland turn)
offscreen with coop_snapshot under Xvfb + Mesa, then checks the picture by colour. Two controls show
the check can fail: an all-grey picture, and the real picture with the tractors placed 30 m away."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rostest
from PIL import Image

PKG_DIR = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
REPO = os.path.abspath(os.path.join(PKG_DIR, "..", "..", ".."))
sys.path.insert(0, os.path.join(PKG_DIR, "scripts"))
import check_snapshot  # noqa: E402


def snapshot_tool():
    import catkin.find_in_workspaces as fiw  # the built executable in devel/ or install/
    found = fiw.find_in_workspaces(["libexec"], project="tractor_coop_viz", path="coop_snapshot")
    if not found:
        raise RuntimeError("coop_snapshot not built")
    return found[0]


class SnapshotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="coop_snapshot_test_")
        env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1")
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", snapshot_tool(),
               "--config", os.path.join(REPO, "config", "rviz", "coop.rviz"), "--out-dir", cls.out,
               "--now", "--wait-stopped", "--timeout", "100"]
        cls.proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=130)
        cls.png = os.path.join(cls.out, "now.png")
        keep = os.environ.get("ROS_TEST_RESULTS_DIR")
        if keep and os.path.exists(cls.png):  # kept beside the results for a human to look at
            shutil.copy(cls.png, os.path.join(keep, "snapshot_test_now.png"))

    def test_tool_wrote_a_snapshot(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stdout.decode(errors="replace")[-3000:])
        self.assertTrue(os.path.exists(self.png))
        with open(os.path.join(self.out, "now.json")) as f:
            meta = json.load(f)
        self.assertEqual(sorted(meta["tractors"]), ["rt1", "rt2"])
        # Held halfway through RT1's first turn: the picture is mid-turn.
        self.assertGreaterEqual(meta["tractors"]["rt1"]["turn_state"], 1)
        self.assertEqual(meta["tractors"]["rt1"]["segment_index"], 1)

    def test_picture_shows_both_tractors_and_their_zones(self):
        self.assertTrue(os.path.exists(self.png), "no snapshot")
        results = check_snapshot.check(self.png, os.path.join(REPO, "config"))
        names = [n for n, _, _ in results]
        for want in ("not blank", "not all grey", "rt1 colour on rt1", "rt2 colour on rt2", "rt1 zone outline",
                     "rt2 zone outline"):
            self.assertIn(want, names)
        failed = [(n, d) for n, ok, d in results if not ok]
        self.assertEqual(failed, [], results)

    def test_check_fails_on_an_all_grey_picture(self):
        self.assertTrue(os.path.exists(self.png), "no snapshot")
        grey = os.path.join(self.out, "grey.png")
        Image.new("RGB", Image.open(self.png).size, (48, 48, 48)).save(grey)
        shutil.copy(os.path.join(self.out, "now.json"), os.path.join(self.out, "grey.json"))
        failed = {n for n, ok, _ in check_snapshot.check(grey, os.path.join(REPO, "config")) if not ok}
        self.assertTrue({"not blank", "not all grey", "rt1 colour on rt1", "rt2 zone outline"} <= failed, failed)

    def test_check_fails_when_the_tractors_are_elsewhere(self):
        self.assertTrue(os.path.exists(self.png), "no snapshot")
        with open(os.path.join(self.out, "now.json")) as f:
            meta = json.load(f)
        for t in meta["tractors"].values():
            t["y"] += 30.0
        moved = os.path.join(self.out, "moved.json")
        with open(moved, "w") as f:
            json.dump(meta, f)
        failed = {n for n, ok, _ in check_snapshot.check(self.png, os.path.join(REPO, "config"), sidecar=moved) if not ok}
        self.assertTrue({"rt1 colour on rt1", "rt2 colour on rt2", "rt1 zone outline", "rt2 zone outline"} <= failed, failed)


if __name__ == "__main__":
    rostest.rosrun("tractor_coop_viz", "snapshot_test", SnapshotTest)

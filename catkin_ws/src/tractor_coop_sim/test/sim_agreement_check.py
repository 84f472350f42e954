#!/usr/bin/python3
"""The ROS graph agrees with the batch simulator on the same scenario and seed (test/sim_agreement.test).

Waits for the metrics recorder's metrics.json (written when both routes are done, or on failure),
runs tractor_coop_batch on the scenario file the nodes loaded (OUT/scenario.yaml), and asserts:
total time within ~total_time_tolerance (relative), each turn's waiting time of each tractor within
~wait_tolerance s, the same pass order (sequence of swaths worked, from both time series), no
collision and every swath covered once.
"""
import csv
import json
import math
import os
import subprocess
import time
import unittest

import rospy
import rostest
import yaml


def swath_sequence(csv_path, tractor, swath_width):
    """Swaths worked in order: floor(y / w) over rows on a pass (T_F 0), debounced over 3 rows."""
    seq, run, current = [], 0, None
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            if int(float(row[f"{tractor}_tf"])) != 0:
                run, current = 0, None
                continue
            s = int(math.floor(float(row[f"{tractor}_y"]) / swath_width))
            if s == current:
                run += 1
            else:
                current, run = s, 1
            if run == 3 and (not seq or seq[-1] != s):
                seq.append(s)
    return seq


def find_batch():
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        p = os.path.join(d, "lib", "tractor_coop_core", "tractor_coop_batch")
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    return None


class SimAgreementTest(unittest.TestCase):
    def test_agrees_with_batch_simulator(self):
        out = rospy.get_param("~out")
        total_tol = rospy.get_param("~total_time_tolerance", 0.02)
        wait_tol = rospy.get_param("~wait_tolerance", 2.0)
        timeout = rospy.get_param("~run_timeout", 270.0)
        metrics_path = os.path.join(out, "metrics.json")
        deadline = time.monotonic() + timeout
        while not os.path.isfile(metrics_path) and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)  # polling for the recorder's file, with a deadline
        self.assertTrue(os.path.isfile(metrics_path), f"no {metrics_path} within {timeout} s")
        # The recorder renames metrics.json into place after every other file is closed.
        with open(metrics_path) as f:
            ros = json.load(f)
        self.assertEqual(ros.get("failure", ""), "", "the ROS run failed")

        scenario = os.path.join(out, "scenario.yaml")
        batch_dir = os.path.join(out, "batch_check")
        exe = find_batch()
        self.assertIsNotNone(exe, "tractor_coop_batch not found on CMAKE_PREFIX_PATH")
        r = subprocess.run([exe, "--scenario", scenario, "--out", batch_dir, "--no-baseline"],
                           capture_output=True, text=True)
        self.assertIn(r.returncode, (0, 1), r.stderr)
        with open(os.path.join(batch_dir, "metrics.json")) as f:
            batch = json.load(f)
        self.assertEqual(batch.get("failure", ""), "")
        rospy.loginfo("ROS graph total %.1f s, batch %.1f s", ros["total_time"], batch["total_time"])

        self.assertFalse(ros["collision"], "collision in the ROS run")
        self.assertTrue(ros["coverage_ok"], f"coverage {ros['swath_coverage']}")
        rel = abs(ros["total_time"] / batch["total_time"] - 1.0)
        self.assertLessEqual(rel, total_tol, f"total time: ROS {ros['total_time']:.1f} s, batch "
                             f"{batch['total_time']:.1f} s ({rel:.2%} apart, tolerance {total_tol:.0%})")
        check_waits = rospy.get_param("~check_waits", True)
        for tr, tb in zip(ros["tractors"], batch["tractors"]):
            self.assertEqual(tr["id"], tb["id"])
            self.assertEqual(len(tr["wait_per_turn"]), len(tb["wait_per_turn"]))
            for k, (a, b) in enumerate(zip(tr["wait_per_turn"], tb["wait_per_turn"])):
                rospy.loginfo("%s turn %d: waited %.1f s in ROS, %.1f s in batch", tr["id"], k, a, b)
                if check_waits:
                    self.assertLessEqual(abs(a - b), wait_tol,
                                         f"{tr['id']} turn {k}: waited {a:.1f} s in ROS, {b:.1f} s in batch")

        with open(scenario) as f:
            doc = yaml.safe_load(f)
        field = doc["field"]
        if isinstance(field, str):
            with open(field) as f:
                field = yaml.safe_load(f)["field"]
        w = float(field["swath_width"])
        for tractor in ("rt1", "rt2"):
            a = swath_sequence(os.path.join(out, "timeseries.csv"), tractor, w)
            b = swath_sequence(os.path.join(batch_dir, "timeseries.csv"), tractor, w)
            self.assertEqual(a, b, f"{tractor} pass order: ROS {a}, batch {b}")
            self.assertGreaterEqual(len(a), 2)


if __name__ == "__main__":
    rospy.init_node("sim_agreement_check")
    rostest.rosrun("tractor_coop_sim", "sim_agreement_check", SimAgreementTest)

"""The ROS graph is as reproducible as the batch simulator (test/sim_agreement_test.sh; docs/main_job.md).

Runs launch/sim_pair.launch (the whole graph on the lock-step clock, rate 0, its own master port,
CAN bus names and LCM port, no bag) on a scenario, runs tractor_coop_batch on the scenario file the
nodes loaded, and compares: total time (relative), each turn's wait of each tractor (s), the pass
order (swaths worked, from both time series), collision and coverage. With --repeat SCENARIO that
scenario runs twice and the two runs' metrics.json and timeseries.csv must be byte-identical.

    python3 sim_agreement.py JUNIT --scenario adjacent_rectangle --scenario skip1 --repeat adjacent_rectangle
"""
import argparse
import csv
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

from fault_harness import Report, free_port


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


def compare(ros, batch):
    """(relative total-time difference, largest per-turn wait difference s, per-tractor (ros, batch) lists)."""
    rel = ros["total_time"] / batch["total_time"] - 1.0
    turns, worst = {}, 0.0
    for tr, tb in zip(ros["tractors"], batch["tractors"]):
        pairs = list(zip(tr["wait_per_turn"], tb["wait_per_turn"]))
        turns[tr["id"]] = pairs
        worst = max([worst] + [abs(a - b) for a, b in pairs])
        if len(tr["wait_per_turn"]) != len(tb["wait_per_turn"]):
            worst = float("inf")
    return rel, worst, turns


def run_pair(repo, scenario, out, timeout):
    """One graph run of `scenario` into `out` (emptied first); returns (metrics or None, wall s)."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    port, lcm_port = free_port(), free_port(socket.SOCK_DGRAM)
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOSTNAME="127.0.0.1",
               ROS_HOME=os.path.join(out, "ros_home"), ROS_LOG_DIR=os.path.join(out, "ros_home", "log"))
    env.pop("ROS_IP", None)
    cmd = ["roslaunch", "-p", str(port), os.path.join(repo, "launch", "sim_pair.launch"), "scenario:=" + scenario,
           "out:=" + out, "run_id:=agree%d_%d" % (os.getpid(), port), "rate:=0", "record_bag:=false",
           "record_lcm:=false", "lcm_url:=udpm://239.255.76.67:%d?ttl=0" % lcm_port]
    start = time.monotonic()
    with open(os.path.join(out, "roslaunch.log"), "w") as log:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGINT)
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    wall = time.monotonic() - start
    path = os.path.join(out, "metrics.json")
    if not os.path.exists(path):
        return None, wall
    with open(path) as f:
        return json.load(f), wall


def run_batch(scenario_yaml, out):
    exe = shutil.which("tractor_coop_batch")
    if exe is None:
        for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
            p = os.path.join(d, "lib", "tractor_coop_core", "tractor_coop_batch")
            if os.access(p, os.X_OK):
                exe = p
                break
    if exe is None:
        return None
    subprocess.run([exe, "--scenario", scenario_yaml, "--out", out, "--no-baseline"], stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    path = os.path.join(out, "metrics.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def swath_width(scenario_yaml):
    import yaml
    with open(scenario_yaml) as f:
        field = yaml.safe_load(f)["field"]
    if isinstance(field, str):
        with open(field) as f:
            field = yaml.safe_load(f)["field"]
    return float(field["swath_width"])


def check_scenario(report, repo, name, out, args):
    """Runs scenario `name` through the graph and the batch simulator; records the cases. Returns the
    graph run's metrics (None when it wrote none)."""
    scenario = os.path.join(repo, "config", "scenarios", name + ".yaml")
    ros, wall = run_pair(repo, scenario, out, args.run_timeout)
    report.measure("%s_wall" % name, wall, "s")
    ok = ros is not None and not ros.get("failure") and all(t.get("route_done") for t in ros.get("tractors", []))
    if not report.check("%s_job_completes" % name, ok, "graph run: metrics %s, failure %r (%s)" % (
            "written" if ros else "missing", ros.get("failure") if ros else None, os.path.join(out, "roslaunch.log"))):
        return ros
    batch = run_batch(os.path.join(out, "scenario.yaml"), os.path.join(out, "batch"))
    if not report.check("%s_batch_runs" % name, batch is not None and not batch.get("failure"),
                        "tractor_coop_batch wrote no metrics or failed: %r" % (batch or {}).get("failure")):
        return ros
    rel, worst, turns = compare(ros, batch)
    report.measure("%s_total_graph" % name, float(ros["total_time"]), "s")
    report.measure("%s_total_batch" % name, float(batch["total_time"]), "s")
    report.measure("%s_total_difference" % name, 100.0 * rel, "%")
    report.measure("%s_largest_turn_wait_difference" % name, worst, "s")
    for tid, pairs in turns.items():
        print("%s %s waits per turn, graph / batch [s]: %s" % (name, tid, ", ".join("%.1f / %.1f" % p for p in pairs)),
              flush=True)
    report.check("%s_no_collision_full_coverage" % name, not ros["collision"] and ros["coverage_ok"],
                 "collision %r, coverage %r" % (ros["collision"], ros["swath_coverage"]))
    report.check("%s_total_time_agrees" % name, abs(rel) <= args.total_tolerance,
                 "graph %.1f s, batch %.1f s: %+.2f %% (tolerance %.2f %%)" % (
                     ros["total_time"], batch["total_time"], 100 * rel, 100 * args.total_tolerance))
    report.check("%s_turn_waits_agree" % name, worst <= args.wait_tolerance,
                 "largest per-turn wait difference %.1f s (tolerance %.1f s): %r" % (worst, args.wait_tolerance, turns))
    w = swath_width(os.path.join(out, "scenario.yaml"))
    orders = {tid: (swath_sequence(os.path.join(out, "timeseries.csv"), tid, w),
                    swath_sequence(os.path.join(out, "batch", "timeseries.csv"), tid, w)) for tid in ("rt1", "rt2")}
    report.check("%s_same_pass_order" % name, all(a == b and len(a) >= 2 for a, b in orders.values()),
                 "pass order graph / batch: %r" % orders)
    return ros


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("junit")
    ap.add_argument("--repo", default=os.path.realpath(os.path.join(os.path.dirname(__file__), "..", "..")))
    ap.add_argument("--scenario", action="append", default=[], help="config/scenarios/NAME.yaml; repeatable")
    ap.add_argument("--repeat", action="append", default=[], help="run NAME a second time: identical outputs")
    ap.add_argument("--total-tolerance", type=float, default=0.005, help="relative, default 0.5 %%")
    ap.add_argument("--wait-tolerance", type=float, default=2.0, help="s per turn, default 2")
    ap.add_argument("--run-timeout", type=float, default=400.0, help="wall s per graph run")
    args = ap.parse_args(argv)
    report = Report("sim_agreement", args.junit)
    tmp = tempfile.mkdtemp(prefix="tcoop_agreement.")
    for name in args.scenario:
        check_scenario(report, args.repo, name, os.path.join(tmp, name), args)
    for name in args.repeat:
        first = os.path.join(tmp, name)
        if not os.path.exists(os.path.join(first, "metrics.json")):
            run_pair(args.repo, os.path.join(args.repo, "config", "scenarios", name + ".yaml"), first, args.run_timeout)
        second = os.path.join(tmp, name + "_again")
        _, wall = run_pair(args.repo, os.path.join(args.repo, "config", "scenarios", name + ".yaml"), second,
                           args.run_timeout)
        report.measure("%s_again_wall" % name, wall, "s")
        same = []
        for f in ("metrics.json", "timeseries.csv"):
            a, b = os.path.join(first, f), os.path.join(second, f)
            same.append(os.path.exists(a) and os.path.exists(b) and open(a, "rb").read() == open(b, "rb").read())
        report.check("%s_two_runs_identical" % name, all(same),
                     "metrics.json identical %s, timeseries.csv identical %s (%s, %s)" % (same[0], same[1], first, second))
    report.write()
    failures = report.failures()
    print("sim_agreement: %d cases, %d failed (runs in %s)" % (len(report.cases), failures, tmp), flush=True)
    if not failures:
        shutil.rmtree(tmp, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

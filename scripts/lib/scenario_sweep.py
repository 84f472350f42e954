#!/usr/bin/python3
"""Randomized scenario sweep of the batch simulator (test/scenario_sweep_test.sh).

Draws seeded scenario variants (row length 10-1000 m, 2-24 swaths, 8-50 m spacing, circle and
rectangle models, adjacent, skip 1 and skip 2 orders, noise seeds 1-3), runs tractor_coop_batch on
each and checks the one rule every accepted configuration must keep: the run is either refused at
load (exit 2, a message naming the key and its value) or it finishes with no collision, no
deadlock, the zone limit kept while both move and every swath worked once (exit 0). The efficiency
against the best single-tractor plan must be <= 100 %; a row above is flagged, and passes only when
the one headland turn the pair saves over one tractor accounts for it (explain_above_limit).

usage: scenario_sweep.py JUNIT.xml [--runs N] [--seed S] [--jobs J] [--keep DIR] [--table FILE] [--batch EXE]
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time

from fault_harness import Report, tool

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# Rows: shorter rows dominate the draw (a 1000 m field takes ~20x the sim time of a 30 m one) but
# every decade of 10-1000 m is covered; the first cases pin the range edges.
ROW_BANDS = ((10.0, 40.0, 0.45), (40.0, 150.0, 0.35), (150.0, 400.0, 0.14), (400.0, 1000.0, 0.06))
ORDERS = ("adjacent", "skip1", "skip2")
MODELS = ("rectangle", "circle")
SEEDS = (1, 2, 3)
# Swath widths: the paper's 2.2 m, and for the circle model also 2.4 m (the circle zones cannot pass
# each other 3 x 2.2 m apart, the widest pass-by of the adjacent order: such runs are refused).
CIRCLE_SWATHS = (2.2, 2.4)
EDGE_CASES = (  # (row length, swaths, spacing, model, order, seed): the corners of the ranges
    (10.0, 2, 8.0, "rectangle", "adjacent", 1), (1000.0, 24, 50.0, "circle", "skip2", 2),
    (10.0, 24, 50.0, "rectangle", "skip1", 3), (1000.0, 2, 8.0, "rectangle", "adjacent", 3),
    (100.0, 8, 12.0, "rectangle", "skip1", 1), (100.0, 12, 12.0, "circle", "adjacent", 1),
)


def draw_case(rng, i):
    """The i-th scenario of the sweep: a dict of its parameters."""
    if i < len(EDGE_CASES):
        row, swaths, spacing, model, order, seed = EDGE_CASES[i]
    else:
        u, acc = rng.random(), 0.0
        lo, hi = ROW_BANDS[-1][:2]
        for lo_b, hi_b, w in ROW_BANDS:
            acc += w
            if u <= acc:
                lo, hi = lo_b, hi_b
                break
        row = round(math.exp(rng.uniform(math.log(lo), math.log(hi))), 1)
        swaths = 2 * rng.randint(1, 12)
        spacing = round(rng.uniform(8.0, 50.0), 1)
        model = MODELS[i % 2]
        order = ORDERS[(i // 2) % 3]
        seed = SEEDS[(i // 6) % 3]
    side = "fixed" if order == "adjacent" else ("fixed", "inner")[(i // 18) % 2]
    width = CIRCLE_SWATHS[(i // 36) % 2] if model == "circle" and i >= len(EDGE_CASES) else 2.2
    return {"index": i, "row_length": row, "swaths": swaths, "spacing": spacing, "model": model,
            "order": order, "seed": seed, "side": side, "swath_width": width}


def scenario_yaml(c):
    """The scenario file of case c (tractors from the repository's config/)."""
    planner = {"turn_speed_kmh": 1.9}
    if c["order"] == "adjacent":
        planner["order"] = "adjacent"
    else:
        planner.update(order="skip", skip=int(c["order"][4:]), turn_type="u_turn", formation_side=c["side"])
    coop = {"safety_model": c["model"], "prediction_horizon": 4.0}
    if c["model"] == "rectangle":
        coop["zone_limit_rectangle"] = 0.5
    # Generous time limit: 4x the single tractor's work at 3 km/h plus an hour.
    work = c["swaths"] * (c["row_length"] + 60.0) / (3.0 / 3.6)
    doc = {
        "name": "sweep%03d" % c["index"],
        "mode": "formation",
        "field": {"type": "rectangle", "row_length": c["row_length"], "swaths": c["swaths"], "swath_width": c["swath_width"],
                  "headland_depth": 7.0},
        "planner": planner,
        "baseline_planner": {"require_turns_inside": False},
        "tractors": {"rt1": os.path.join(REPO, "config/tractors/rt1.yaml"),
                     "rt2": os.path.join(REPO, "config/tractors/rt2.yaml")},
        "formation": {"set_spacing": c["spacing"]},
        "cooperation": coop,
        "sim": {"seed": c["seed"], "time_limit": round(4.0 * work + 3600.0)},
    }
    return json.dumps(doc)  # JSON is YAML


def run_case(batch, c, work_dir):
    """Runs one case; returns c with the outcome fields added."""
    d = os.path.join(work_dir, "case%03d" % c["index"])
    os.makedirs(d, exist_ok=True)
    scen = os.path.join(d, "scenario.yaml")
    with open(scen, "w") as f:
        f.write(scenario_yaml(c) + "\n")
    t0 = time.monotonic()
    try:
        p = subprocess.run([batch, "--scenario", scen, "--out", os.path.join(d, "out")], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=120)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        rc, out, err = "timeout", "", "no result after 120 s"
    r = dict(c, rc=rc, wall=time.monotonic() - t0, stdout=out.strip(), stderr=err.strip(), metrics=None, file=scen)
    mpath = os.path.join(d, "out", "metrics.json")
    if rc in (0, 1) and os.path.isfile(mpath):
        with open(mpath) as f:
            r["metrics"] = json.load(f)
    return r


def judge(r):
    """(verdict, why): verdict 'refused', 'ok' or 'FAIL'."""
    if r["rc"] == 2:
        msg = r["stderr"]
        # A refusal names the key with its value ("<key> = <value>: <why>").
        if re.search(r"[a-z_]+(\.[a-z0-9_]+)+ = .+?: ", msg):
            return "refused", msg.splitlines()[-1] if msg else ""
        return "FAIL", "exit 2 without a message naming key and value: " + msg[-300:]
    m = r["metrics"]
    if r["rc"] not in (0, 1) or m is None:
        return "FAIL", "exit %s, no metrics: %s" % (r["rc"], r["stderr"][-300:])
    bad = []
    if m.get("collision"):
        bad.append("collision (min zone %.3f m, min rect %.3f m)" % (m["min_zone_distance"], m["min_rect_distance"]))
    if m.get("limit_violated_moving"):
        bad.append("zone %.3f m below the limit %.2f m while both moved" % (m["min_zone_distance_both_moving"],
                                                                         m["zone_limit"]))
    if m.get("deadlock") or m.get("failure"):
        bad.append("failure: " + (m.get("failure") or "deadlock"))
    if not m.get("coverage_ok"):
        bad.append("coverage " + str(m.get("swath_coverage")))
    if r["rc"] != 0:
        bad.append("exit %s" % r["rc"])
    if bad:
        return "FAIL", "; ".join(bad)
    return "ok", ""


def best_efficiency(m):
    """E_w against the best single-tractor plan (the metrics' name), None when absent."""
    v = m.get("efficiency_improvement_best") if m else None
    return v if isinstance(v, (int, float)) else None


WORK_SPEED = 3.0 / 3.6  # m/s on the passes (the planner's default, as in every sweep scenario)


def explain_above_limit(r):
    """(explained, text) for an accepted row with E_w against the best single plan above 100 %.

    With P swaths one tractor drives P - 1 headland turns, the pair 2 (P / 2 - 1) = P - 2 in total:
    one turn fewer. So two tractors may take less than half the best single time by up to one
    turn of that plan; the mean turn of the single plan is its time less the P passes, over P - 1."""
    m = r["metrics"]
    p = r["swaths"]
    t_best, t_pair = m["best_single_total_time"], m["total_time"]
    excess = t_best - 2.0 * t_pair
    t_turn = (t_best - p * r["row_length"] / WORK_SPEED) / (p - 1)
    text = ("%d swaths: one tractor turns %d times, the pair %d times in total; the turn it saves (%.1f s in %s) "
            "exceeds its %.1f s below half the single time" % (p, p - 1, p - 2, t_turn, m["best_single_plan"], excess))
    return excess <= t_turn, text


def describe(r):
    return "row %.1f m, %d swaths of %.1f m, spacing %.1f m, %s, %s%s, seed %d" % (
        r["row_length"], r["swaths"], r["swath_width"], r["spacing"], r["model"], r["order"],
        "" if r["order"] == "adjacent" else " (" + r["side"] + " side)", r["seed"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("junit")
    ap.add_argument("--runs", type=int, default=216)
    ap.add_argument("--seed", type=int, default=20261221)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--keep", default="", help="keep the case directories here")
    ap.add_argument("--table", default="", help="write every row as JSON lines here")
    ap.add_argument("--batch", default="", help="tractor_coop_batch to run (default: the built one)")
    a = ap.parse_args()
    report = Report("scenario_sweep", a.junit)
    batch = a.batch or tool("tractor_coop_core", "tractor_coop_batch")
    if not batch:
        report.check("setup", False, "tractor_coop_batch is not built")
        report.write()
        return 1
    rng = random.Random(a.seed)
    cases = [draw_case(rng, i) for i in range(a.runs)]
    work = a.keep or tempfile.mkdtemp(prefix="scenario_sweep.")
    t0 = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        results = list(ex.map(lambda c: run_case(batch, c, work), cases))
    wall = time.monotonic() - t0

    counts = {"ok": 0, "refused": 0, "FAIL": 0}
    worst = None  # the accepted row with the highest E_w against the best single plan
    rows = []
    for r in results:
        verdict, why = judge(r)
        counts[verdict] += 1
        e_best = best_efficiency(r["metrics"])
        r.update(verdict=verdict, why=why, e_best=e_best)
        rows.append(r)
        if verdict == "ok" and e_best is not None and (worst is None or e_best > worst["e_best"]):
            worst = r
        report.check("case%03d %s" % (r["index"], describe(r)), verdict != "FAIL", why + " (" + r["file"] + ")")
        if verdict == "ok":
            name = "case%03d E_w vs best single plan <= 100 %%" % r["index"]
            if e_best is None:
                report.check(name, False, "no E_w against the best single plan in the metrics")
            elif e_best > 1.0:
                explained, text = explain_above_limit(r)
                r["explanation"] = text
                print("FLAGGED case%03d: E_w %.1f %% against %s: %s" % (r["index"], 100 * e_best,
                                                                       r["metrics"]["best_single_plan"], text))
                report.check(name + " (flagged: above, explained)", explained,
                             "E_w %.1f %% not explained by the turn the pair saves: %s" % (100 * e_best, text))
            else:
                report.check(name, True, "")
    print("\n%-8s %5s" % ("outcome", "runs"))
    for k in ("ok", "refused", "FAIL"):
        print("%-8s %5d" % (k, counts[k]))
    refusals = {}
    for r in rows:
        if r["verdict"] == "refused":
            key = r["why"].split(": ", 1)[-1].split(" = ", 1)[0]
            refusals[key] = refusals.get(key, 0) + 1
    for k, n in sorted(refusals.items()):
        print("  refused by %-40s %d" % (k, n))
    report.measure("sweep_runs", len(rows), "runs")
    report.measure("sweep_ok", counts["ok"], "runs")
    report.measure("sweep_refused", counts["refused"], "runs")
    report.measure("sweep_failed", counts["FAIL"], "runs")
    report.measure("sweep_wall_time", wall, "s")
    if worst is not None:
        m = worst["metrics"]
        print("worst row: %s: E_w %.1f %% against the best single plan (%s, %.1f min), %.1f %% against the adjacent "
              "single run; per robot %.1f %%; two tractors %.1f min" % (
                  describe(worst), 100 * worst["e_best"], m.get("best_single_plan"),
                  (m.get("best_single_total_time") or float("nan")) / 60.0,
                  100 * (m.get("efficiency_improvement") or float("nan")),
                  100 * (m.get("efficiency_per_robot_best") or float("nan")), m["total_time"] / 60.0))
        report.measure("sweep_worst_e_best", 100 * worst["e_best"], "%")
    if a.table:
        with open(a.table, "w") as f:
            for r in rows:
                f.write(json.dumps({k: v for k, v in r.items() if k not in ("stdout",)}) + "\n")
    print("sweep: %d runs in %.1f s wall with %d workers" % (len(rows), wall, a.jobs))
    report.write()
    return 0 if report.failures() == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

"""Reproduces Zhang & Noguchi 2016's simulation results with the batch simulator: runs every
scenario in config/scenarios/ (plus adjacent_rectangle on noise seeds 2 and 3 and the randomized
scenario sweep), plots each run (PNG) and writes docs/reproduction.md, a table of the paper's
figures (config/reference/paper_figures.yaml, which core_sim_test's Reproduction.* asserts too)
next to ours with the difference.

Run by scripts/reproduce: python3 -m tractor_coop_systest.reproduce --batch PATH [--out DIR]
[--doc FILE] [--no-plots]
"""
import argparse
import functools
import json
import os
import subprocess
import sys

import yaml

from tractor_coop_systest import REPO

SCENARIOS = ["adjacent_circle", "adjacent_rectangle", "skip1", "skip2", "spacing34", "field500", "single"]
PAPER_FIGURES = os.path.join(REPO, "config", "reference", "paper_figures.yaml")

# Hand-written explanation of the differences (kept true to the table by whoever changes the model).
NOTES = """
What we chose where the paper is silent, and what it does to the figures:

- **Actuator dead time.** Our tractors have the 1.8 s command-to-response delay the paper measured
  in its field test (`config/tractors/*.yaml`); the paper's simulation apparently had none (it
  blames the delay for the field test's shorter waits). A held tractor rolls on for 1.8 s plus
  braking, so the cooperation predicts the zone distance 4.0 s ahead (`prediction_horizon`: stop
  command to standstill, 1.8 s dead time + 2.1 s braking from 3 km/h at 0.4 m/s^2, rounded up;
  the same in every scenario), from the observed *and* the intended speed along the steered arc,
  capped at each tractor's own next planned stop (docs/cooperation.md, "What callers must fill"),
  and the observations use the follower's vehicle view (docs/simulator.md). With 3.0 s the circle
  zones closed to -0.08 m while both moved; with 4.5 s the circle run's RT1 waited 52.3 s (+28 %)
  (both measured on the paper's 2.2 m swaths, before the circle run moved to 2.4 m).
- **Turn speed.** 1.9 km/h (`planner.turn_speed_kmh` in every scenario), calibrated in an earlier
  version so that RT1's closed-loop adjacent 9-state turn (cusps and steering-in-place included)
  lasted about the paper's 52.3 s; the planner's open-loop default (1.66 km/h) gives 52.4 s on paper
  but about 59 s driven, since the tractor stops at each of the four cusps. Now that RT1 drives
  every adjacent reverse leg T_F 7 next to the waiting RT2, the row "RT1 adjacent turn time" reads
  55.7 s (+7 %; no target). 2.0 km/h gives 53.9 s and E_w 78.6 % (single tractor 34.74 min, pair
  19.45 min, every leg driven; before the reverse leg was judged once it abandoned one leg there and
  read 79.6 %); we kept 1.9 km/h and report the turn time as it is.
- **Headland, start and end.** 7 m headlands (planning's default; the paper gives none). RT2 starts
  12 m behind RT1. At the end RT1 drives 7.1 m on into the headland ("park-out") so RT2 can finish
  its last pass beside it: on 2.2 m swaths the 2.3 m wide rectangles overlap sideways. The single
  tractor's first adjacent U-turn (w = 2.2 m < 2r) swings 0.7 m past the field side; the baseline
  allows it (`baseline_planner: {require_turns_inside: false}`).
- **Deadlock avoidance judged where the held RT2 comes to rest.** The paper's step 2 lets RT1
  abandon its reverse leg (T_F 7 -> 8) when RT2 has already stopped and the zones are too close.
  Until commit ea586db our check used the zone prediction that also asks "where would RT2 go if it
  were let go" (its intended speed over 4 s), so RT1 abandoned the leg in all 5 adjacent turns,
  arrived at its step-3 waiting point early and waited 30.0 s, while RT2 waited 20.5 s and the
  pair finished in 19.14 min (E_w 83.4 %). Each tractor now reports how far it still rolls if held
  (`rest_distance`: its commands in flight over the dead time plus braking, by its own vehicle
  model), and RT1 abandons the leg only if its predicted leg comes within the limit of RT2 rolling
  to rest. The leg is judged once, when RT1's navigator starts it (the tractor, a dead time behind,
  still settles to F), and again only if RT2 comes to rest anew; a tractor still rolling to the
  cusp predicts the leg after it to its planned end (the leg's length less the rollout). Judged
  every cycle from the vehicle view, as before, the decision came a dead time after the reverse
  commands had gone out (RT1 then backed up to 0.6 m into a waiting RT2: circle runs of the sweep
  with short rows overlapped by 0.12 m) and re-rolled the GNSS noise every cycle on a prediction
  that ran up to twice the rollout past the leg's end. In the adjacent turns the whole leg keeps
  the zones above the limit (minimum 0.56 m, limit 0.5 m; the paper's minimum zone distance is 0.76
  m at 5.2 m robot distance), so RT1 drives it, as its waits next to RT2's in the paper (25.5
  against 24.4 s) suggest.
- **Efficiency 74.2 % (adjacent, 12 m): ours 78.5 %, within 5 pp on noise seeds 1, 2 and 3**
  (78.5 / 78.6 / 78.5 %, table above; `Reproduction.AdjacentEfficiencyWithin5PointsOnThreeSeeds`).
  Seeds 2 and 3 gave 79.6 % and 79.3 % while the reverse leg was judged every cycle: RT1 abandoned
  1 of its 5 legs on a noisy estimate. The rest of the gap is in the paper's own figures: they leave about 60 s of its
  19.8 min unexplained (6 passes of 100 m at 3 km/h = 12 min, plus 5 turns of 52.3 s + 25.5 s
  wait = 6.5 min, plus RT2's 12 m lag = 18.7 min); our pair takes 19.67 min and our single
  tractor 35.11 min (paper 34.5, +2 %). We did not pad the run. The job time runs until the last
  tractor (RT2) has finished its last swath (RT1 is done 11.7 s earlier). Against the best single
  plan (skip 2, forward turns: 31.30 min) the same pair gains 59.1 % (per robot 79.6 %): the
  paper's baseline is its adjacent single run, whose reversing U-turns cost one tractor 3.8 min.
- **Skip paths: Table 1's "skip 1" and "skip 2" rows are the two kinds of turn of one run.** The
  paper runs one skip simulation (Fig. 10): "the robot always turns left and skips 1 or 2 paths to
  enter the next path", on its 6-path map. With 6 paths the only order whose jumps all reach 8 m is
  Eq. 16 with m = 5, 1 -> 4 -> 2 -> 5 -> 3 -> 6, which alternates a jump over 2 paths (13.2 m) and a
  jump over 1 path (8.8 m), every turn in the same sense, i.e. always left: a separate "skip 2" run
  is impossible on that map (6 paths admit no order with every jump over 2 paths). So the skip rows
  above are our `skip1` scenario (that order) with its turns split by the number of paths they
  skip: turns over 1 path 17.3 / 15.9 s (paper 17.6 / 16.2), over 2 paths 13.8 / 12.2 s (12.4 /
  11.2); skip 2 < skip 1 < adjacent for both tractors, and RT1 waits 1.4-1.6 s longer than RT2, as
  in the paper (1.2-1.4 s). The minimum distances follow the paper's pattern too (turns over 2
  paths keep further apart: 6.66 m / 1.24 m against 5.83 m / 0.78 m; paper 7.8 / 1.62 against
  5.2 / 0.76). Earlier versions of this page compared
  the paper's rows with the means of two separate runs, `skip1` and an 8-pass `skip2` (Eq. 15 with
  m = 7: jumps over 3 and 2 paths); there RT1 waited 15.2 and 15.4 s and "skip 2 < skip 1" failed.
  `skip2` stays as a scenario of its own (a wider skip order on 8 passes; waits 15.9 / 10.1 s, 3 of
  7 reverse legs abandoned) and runs in the agreement test. The turn: the paper has one turning
  procedure (Fig. 4, T_F 1-9) and says skipping paths makes w > 8 m so that C->D is driven forward;
  T_F 6-8 (straight to F, back to E, re-initialise) stay, and its deadlock text names T_F 7 for
  every turn, so the skip scenarios plan that turn (`planner.turn_type: u_turn`) instead of a
  Dubins loop without T_F 6-8 (which waited only 7.4 / 7.3 s). The side rule: forward-only turns
  for both robots need RT1 on the same side of every pass (`planner.formation_side: fixed`); RT1 on
  the inside of the turns (`inner`) would make RT1's jumps over 1 path 3 swaths = 6.6 m < 2r, a
  reversing turn. With the fixed side, RT1 waits longer in the turns where it is on the side the
  pair leaves (the jumps over 1 path here) than where it is on the side it jumps to.
- **Circle model: refused on the paper's 2.2 m swaths, run on 2.4 m.** The circle radii of Eq. 1
  are 3.213 m and 3.495 m (sum 6.708 m). In the adjacent order RT1's next pass lies three swaths
  (6.6 m) from RT2's current one, and after each turn RT1 drives that whole pass past RT2, which
  waits at its pass end (step 1, then the zone rule): RT2 cannot leave its pass before RT1 has left
  the headland, and nothing can hold RT1 off its next pass, so no wait rule keeps the circles apart;
  the distance is 6.6 - 6.708 = -0.11 m by construction (the paper's own circle run has exactly this
  geometry: minimum robot distance 6.6 m). Such a configuration is now refused at load
  (`cooperation.safety_model = circle: ... 6.600 m away; ... need a distance in [6.908, inf) m`,
  6.708 m plus 2 x 0.1 m tracking allowance; sim/PassClearance, checked for every formation
  scenario). `adjacent_circle` therefore runs on 2.4 m swaths (7.2 m between the passes, the rest
  as the paper): the held RT2 waits until the zones clear, the circle distance never falls below
  0 (minimum in the safety table below) and the rectangles stay >= 0.56 m apart. Against the
  paper's 40.8 / 38.3 s our waits are those of the Table 1 row "adjacent, circle": RT1 waits longer
  than in the rectangle run (the paper's ordering), but RT1 abandons all 5 reverse legs (the circles
  come too close to the waiting RT2 there), so RT2 is let go sooner and waits less than in the
  rectangle run; before the change (2.2 m swaths, circles overlapping by 0.12 m) the waits were
  50.9 / 40.3 s.
- **RT1 waits longer than RT2**: by 3.9 s in the adjacent turns (paper 1.1 s), by 1.4 s and 1.6 s
  in the skip run's turns over 1 and 2 paths (paper 1.4 and 1.2 s). RT1's wait is set by step 3
  (RT1 holds 12 m into the next pass until RT2 is on it), RT2's by steps 1 and 2, and our RT2
  resumes as soon as RT1 is clear by the predicted zone distance plus hysteresis.
"""


def log(msg):
    print("[reproduce] %s" % msg, file=sys.stderr, flush=True)


def paper_figures():
    with open(PAPER_FIGURES) as f:
        return yaml.safe_load(f)


def run_all(batch, out, plots):
    """The batch runs the report reads; False when a run wrote no metrics."""
    for s in SCENARIOS:
        log("scenario %s" % s)
        # A failed run (collision, deadlock, coverage) still writes its metrics: the report shows it.
        if subprocess.run([batch, "--scenario", os.path.join(REPO, "config", "scenarios", s + ".yaml"),
                           "--out", os.path.join(out, s)]).returncode != 0:
            log("scenario %s: run reported a failure" % s)
        if not os.path.isfile(os.path.join(out, s, "metrics.json")):
            log("error: scenario %s wrote no metrics" % s)
            return False
        if plots and subprocess.run([sys.executable, os.path.join(REPO, "scripts", "lib", "plot_run.py"),
                                     os.path.join(out, s)]).returncode != 0:
            log("error: plotting %s failed" % s)
            return False
    # E_w on 3 noise seeds (Reproduction.AdjacentEfficiencyWithin5PointsOnThreeSeeds asserts the same).
    for seed in (2, 3):
        log("scenario adjacent_rectangle, seed %d" % seed)
        if subprocess.run([batch, "--scenario", os.path.join(REPO, "config", "scenarios", "adjacent_rectangle.yaml"),
                           "--out", os.path.join(out, "adjacent_rectangle_seed%d" % seed),
                           "--seed", str(seed)]).returncode != 0:
            log("adjacent_rectangle seed %d: run reported a failure" % seed)
    # The randomized scenario sweep (the test/scenario_sweep_test.sh draw): its counts and worst row.
    log("scenario sweep")
    with open(os.path.join(out, "sweep.log"), "w") as sweep_log:
        if subprocess.run([sys.executable, os.path.join(REPO, "scripts", "lib", "scenario_sweep.py"),
                           os.path.join(out, "sweep.xml"), "--batch", batch,
                           "--table", os.path.join(out, "sweep.jsonl")],
                          stdout=sweep_log, stderr=subprocess.STDOUT).returncode != 0:
            log("scenario sweep reported failures (see %s)" % os.path.join(out, "sweep.log"))
    return True


def write_report(out, doc, repo=REPO):
    """docs/reproduction.md from the runs under `out`."""
    P = paper_figures()
    M = {s: json.load(open(os.path.join(out, s, "metrics.json"))) for s in SCENARIOS}

    def wait(s, i):
        return M[s]["tractors"][i]["mean_wait_per_turn"]

    @functools.lru_cache(maxsize=None)  # read each time series once
    def turn_windows(s):
        """Per formation turn k of scenario s: (paths skipped, t from RT1 leaving its pass, t when RT2
        is on its next pass), from the time series; the jump from RT1's lateral move over its turn."""
        import csv
        import yaml
        with open(os.path.join(repo, "config", "scenarios", s + ".yaml")) as f:
            field = yaml.safe_load(f)["field"]
        if isinstance(field, str):
            with open(os.path.join(repo, "config", field)) as f:
                field = yaml.safe_load(f)["field"]
        pass_width = 2.0 * float(field["swath_width"])
        starts, ends, prev1, prev2 = [], [], 0, 0
        with open(os.path.join(out, s, "timeseries.csv")) as f:
            for r in csv.DictReader(f):
                tf1, tf2 = int(float(r["rt1_tf"])), int(float(r["rt2_tf"]))
                if tf1 and not prev1:
                    starts.append((float(r["t"]), float(r["rt1_y"])))
                if prev1 and not tf1:
                    starts[-1] = starts[-1] + (float(r["rt1_y"]),)
                if prev2 and not tf2:
                    ends.append(float(r["t"]))
                prev1, prev2 = tf1, tf2
        return [(round(abs(st[2] - st[1]) / pass_width) - 1, st[0], e) for st, e in zip(starts, ends) if len(st) == 3]

    def waits_skipping(s, i, skipped):
        """Mean wait of tractor i over the turns of s that skip `skipped` paths."""
        w = [x for (k, _, _), x in zip(turn_windows(s), M[s]["tractors"][i]["wait_per_turn"]) if k == skipped]
        return sum(w) / len(w)

    def minima_skipping(s, skipped):
        """Smallest antenna and zone distances during the turns of s that skip `skipped` paths."""
        import csv
        windows = [(a, b) for k, a, b in turn_windows(s) if k == skipped]
        ant, zone = float("inf"), float("inf")
        with open(os.path.join(out, s, "timeseries.csv")) as f:
            for r in csv.DictReader(f):
                t = float(r["t"])
                if any(a <= t <= b for a, b in windows):
                    ant = min(ant, float(r["antenna_distance"]))
                    zone = min(zone, float(r["zone_distance"]))
        return ant, zone

    rows = []   # (what, paper, ours, unit, kind, tolerance) kind: rel | abs | info
    wt, ew, tol = P["work_time_min"], P["efficiency_improvement_pct"], P["tolerance"]
    ant, zone, pp = P["min_antenna_distance_m"], P["min_zone_distance_m"], tol["efficiency_pp"]
    def row(what, paper, ours, unit, kind="info", tol=None):
        rows.append((what, paper, ours, unit, kind, tol))

    # Table 1's skip rows are the two kinds of turn of the paper's one skip run (6 paths, Eq. 16 with
    # m = 5: jumps over 2 and 1 paths alternately): our skip1 scenario, split by jump.
    W = {"adjacent_rectangle": (wait("adjacent_rectangle", 0), wait("adjacent_rectangle", 1)),
         "skip1": (waits_skipping("skip1", 0, 1), waits_skipping("skip1", 1, 1)),
         "skip2": (waits_skipping("skip1", 0, 2), waits_skipping("skip1", 1, 2)),
         "adjacent_circle": (wait("adjacent_circle", 0), wait("adjacent_circle", 1))}
    for s, label in [("adjacent_rectangle", "adjacent, rectangle"),
                     ("skip1", "skip 1 path (skip run, turns over 1 path)"),
                     ("skip2", "skip 2 paths (skip run, turns over 2 paths)"),
                     ("adjacent_circle", "adjacent, circle (2.4 m swaths)")]:
        p = P["table1_wait_per_turn_s"][s]
        row(f"Table 1: RT1 wait per turn, {label}", p["rt1"], W[s][0], "s", "rel", tol["wait_rel"])
        row(f"Table 1: RT2 wait per turn, {label}", p["rt2"], W[s][1], "s", "rel", tol["wait_rel"])
    ar = M["adjacent_rectangle"]
    row("RT1 adjacent turn time (driving, holds excluded)", P["rt1_adjacent_turn_time_s"], ar["tractors"][0]["turn_drive_time_mean"], "s")
    row("two tractors, adjacent, rectangle: work time", wt["pair_adjacent_rectangle"], ar["total_time"] / 60, "min")
    row("one tractor, same field: work time", wt["single_adjacent"], ar["single_total_time"] / 60, "min")
    row("efficiency improvement E_w, adjacent, 12 m", ew["adjacent_rectangle"], 100 * ar["efficiency_improvement"], "%", "abs", pp)
    row("two tractors, 34 m spacing: work time", wt["pair_spacing34"], M["spacing34"]["total_time"] / 60, "min")
    row("efficiency improvement E_w, 34 m spacing", 100 * (wt["single_adjacent"] / wt["pair_spacing34"] - 1),
        100 * M["spacing34"]["efficiency_improvement"], "%", "abs", pp)
    row("efficiency improvement E_w, 500 m rows", ew["field500"], 100 * M["field500"]["efficiency_improvement"], "%", "abs", pp)
    row("min robot (antenna) distance, adjacent, circle (2.4 m swaths)", ant["adjacent_circle"], M["adjacent_circle"]["min_antenna_distance"], "m")
    row("min robot (antenna) distance, adjacent, rectangle", ant["adjacent_rectangle"], ar["min_antenna_distance"], "m")
    row("min zone distance, adjacent, rectangle", zone["adjacent_rectangle"], ar["min_zone_distance"], "m")
    m1, m2 = minima_skipping("skip1", 1), minima_skipping("skip1", 2)
    row("min robot (antenna) distance, skip run, turns over 1 path", ant["skip_turns_over_1_path"], m1[0], "m")
    row("min zone distance, skip run, turns over 1 path", zone["skip_turns_over_1_path"], m1[1], "m")
    row("min robot (antenna) distance, skip run, turns over 2 paths", ant["skip_turns_over_2_paths"], m2[0], "m")
    row("min zone distance, skip run, turns over 2 paths", zone["skip_turns_over_2_paths"], m2[1], "m")

    def verdict(paper, ours, kind, tol):
        if kind == "rel":
            ok = abs(ours - paper) <= tol * paper
            return ("within" if ok else "**outside**") + f" {int(tol * 100)} %"
        if kind == "abs":
            ok = abs(ours - paper) <= tol
            return ("within" if ok else "**outside**") + f" {tol:g} pp"
        return ""

    def rel(paper, ours, kind):
        d = ours - paper
        return f"{d:+.2f}" + (f" ({100 * d / paper:+.0f} %)" if kind != "abs" and paper else "")

    def orderings():
        checks = [
            ("circle waits longer than rectangle (RT1)", wait("adjacent_circle", 0) > wait("adjacent_rectangle", 0)),
            ("circle waits longer than rectangle (RT2)", wait("adjacent_circle", 1) > wait("adjacent_rectangle", 1)),
            ("skip 1 < adjacent (RT1)", W["skip1"][0] < W["adjacent_rectangle"][0]),
            ("skip 2 < skip 1 (RT1)", W["skip2"][0] < W["skip1"][0]),
            ("skip 1 < adjacent (RT2)", W["skip1"][1] < W["adjacent_rectangle"][1]),
            ("skip 2 < skip 1 (RT2)", W["skip2"][1] < W["skip1"][1]),
            ("E_w: 12 m < 34 m spacing", ar["efficiency_improvement"] < M["spacing34"]["efficiency_improvement"]),
            ("E_w: 100 m < 500 m rows", ar["efficiency_improvement"] < M["field500"]["efficiency_improvement"]),
        ]
        return checks

    try:
        commit = subprocess.run(["git", "-C", repo, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    except OSError:
        commit = "?"

    L = []

    def table(title, header, align):
        L.extend(["## " + title, "", header, align])

    formation = [(s, m) for s, m in M.items() if m["mode"] != "single"]
    L.append("# Reproduction of Zhang & Noguchi (2016), simulation results")
    L.append("")
    L.append("Generated by `scripts/reproduce` (do not edit by hand) from fresh runs of the batch simulator "
             f"(`tractor_coop_batch`, commit {commit}) on the scenarios in `config/scenarios/`. The same figures are "
             "asserted by the gtest `core_sim_test` (`Reproduction.*`), which recomputes them in-process. "
             "Definitions of every figure: `docs/simulator.md`. Plots of each run (distances, velocities, "
             "trajectories, as the paper's Fig. 5-14) are written next to its metrics under the `--out` directory "
             "(default `catkin_ws/build/reproduce/<scenario>/`).")
    L.append("")
    table("The paper's figures next to ours", "| figure | paper | ours | difference | target |", "|---|---:|---:|---:|---|")
    for what, paper, ours, unit, kind, tol in rows:
        L.append(f"| {what} | {paper:.2f} {unit} | {ours:.2f} {unit} | {rel(paper, ours, kind)} | {verdict(paper, ours, kind, tol)} |")
    L.append("")
    L.append("## Orderings")
    L.append("")
    for what, ok in orderings():
        L.append(f"- {what}: {'holds' if ok else '**does not hold**'}")
    L.append("")
    table("Safety, deadlock and coverage in every scenario",
          "| scenario | total time | min zone distance (model) | at | min zone while both move | limit | collision "
          "| deadlock / failure | every swath once | lateral RMS on passes RT1 / RT2 |",
          "|---|---:|---:|---:|---:|---:|---|---|---|---|")
    for s, m in M.items():
        if m["mode"] == "single":
            L.append(f"| {s} | {m['total_time'] / 60:.2f} min | - | - | - | - | - | {m['failure'] or 'no'} | "
                     f"{'yes' if m['coverage_ok'] else '**no**'} | {m['tractors'][0]['lateral_rms_pass']:.3f} m |")
            continue
        zm = m["min_zone_distance_both_moving"]
        L.append(f"| {s} | {m['total_time'] / 60:.2f} min | {m['min_zone_distance']:.2f} m ({m['safety_model']}) | "
                 f"{m['min_zone_distance_time']:.0f} s | {zm if zm is None else f'{zm:.2f} m'} | {m['zone_limit']:.2f} m | "
                 f"{'**yes**' if m['collision'] else 'no'} | {('**' + m['failure'][:120] + '**') if m['failure'] else 'no'} | "
                 f"{'yes' if m['coverage_ok'] else '**no**'} | "
                 f"{m['tractors'][0]['lateral_rms_pass']:.3f} / {m['tractors'][1]['lateral_rms_pass']:.3f} m |")
    L.append("")
    table("Per-turn waits (s)", "| scenario | RT1 | RT2 | RT1 deadlock-avoidance skips (T_F 7 -> 8) |",
          "|---|---|---|---:|")
    for s, m in formation:
        t1, t2 = m["tractors"]
        L.append(f"| {s} | {', '.join(f'{w:.1f}' for w in t1['wait_per_turn'])} | "
                 f"{', '.join(f'{w:.1f}' for w in t2['wait_per_turn'])} | {t1['skipped_turn_steps']} |")
    L.append("")
    L.append("## Efficiency: both definitions, against the adjacent single run and the best single plan")
    L.append("")
    L.append("E_w = T_one / T_fleet - 1 is the paper's gain over one tractor (limit 100 % for two); per robot = "
             "T_one / (N T_fleet) (limit 100 %). The paper's T_one is its adjacent single run: the scenario's own "
             "baseline (`baseline_planner`, adjacent with reversing U-turns). The best single plan is the fastest of "
             "the orders the planner offers one tractor (adjacent, skip 1 to 4, turn type auto; "
             "`singlePlanCandidates`): skip orders whose turns are forward (w >= 2r) beat the adjacent order's "
             "reversing turns, so skip runs no longer show more than the two-tractor limit.")
    L.append("")
    L.append("| scenario | T_fleet | T_one adjacent | E_w | per robot | best single plan | T_best | E_w vs best | per robot vs best |")
    L.append("|---|---:|---:|---:|---:|---|---:|---:|---:|")
    for s, m in formation:
        L.append(f"| {s} | {m['total_time'] / 60:.2f} min | {m['single_total_time'] / 60:.2f} min | "
                 f"{100 * m['efficiency_improvement']:.1f} % | {100 * m['efficiency_per_robot']:.1f} % | "
                 f"{m['best_single_plan']} | {m['best_single_total_time'] / 60:.2f} min | "
                 f"{100 * m['efficiency_improvement_best']:.1f} % | {100 * m['efficiency_per_robot_best']:.1f} % |")
    L.append("")
    L.append(f"## E_w on three noise seeds (adjacent, rectangle, 12 m; paper {P['efficiency_improvement_pct']['adjacent_rectangle']:g} %)")
    L.append("")
    L.append("| seed | E_w | T_fleet | RT1 / RT2 wait per turn | RT1 reverse legs abandoned |")
    L.append("|---:|---:|---:|---|---:|")
    for seed, name in [(1, "adjacent_rectangle"), (2, "adjacent_rectangle_seed2"), (3, "adjacent_rectangle_seed3")]:
        m = M[name] if name in M else json.load(open(os.path.join(out, name, "metrics.json")))
        L.append(f"| {seed} | {100 * m['efficiency_improvement']:.1f} % | {m['total_time'] / 60:.2f} min | "
                 f"{m['tractors'][0]['mean_wait_per_turn']:.1f} / {m['tractors'][1]['mean_wait_per_turn']:.1f} s | "
                 f"{m['tractors'][0]['skipped_turn_steps']} |")
    L.append("")
    L.append("## Randomized scenario sweep (test/scenario_sweep_test.sh)")
    L.append("")
    sweep = [json.loads(x) for x in open(os.path.join(out, "sweep.jsonl"))] if os.path.exists(os.path.join(out, "sweep.jsonl")) else []
    if sweep:
        n = {k: sum(1 for r in sweep if r["verdict"] == k) for k in ("ok", "refused", "FAIL")}
        L.append(f"{len(sweep)} seeded variants (rows 10-1000 m, 2-24 swaths, 8-50 m spacing, circle and rectangle, "
                 f"adjacent / skip 1 / skip 2, noise seeds 1-3): {n['ok']} ran to the end with no collision, no deadlock, "
                 f"the zone limit kept while both moved and every swath once; {n['refused']} were refused at load "
                 f"naming the key, value and range; {n['FAIL']} failed.")
        L.append("")
        ran = [r for r in sweep if r["verdict"] == "ok" and r.get("e_best") is not None]
        if ran:
            w = max(ran, key=lambda r: r["e_best"])
            m = w["metrics"]
            L.append("Worst row (highest E_w against the best single plan):")
            L.append("")
            L.append("| row | swaths | spacing | model | order | seed | T_fleet | best single plan | T_best | E_w vs best | E_w vs adjacent single | per robot vs best |")
            L.append("|---:|---:|---:|---|---|---:|---:|---|---:|---:|---:|---:|")
            L.append(f"| {w['row_length']:.1f} m | {w['swaths']} x {w['swath_width']:.1f} m | {w['spacing']:.1f} m | {w['model']} | "
                     f"{w['order']} | {w['seed']} | {m['total_time'] / 60:.2f} min | {m['best_single_plan']} | "
                     f"{m['best_single_total_time'] / 60:.2f} min | {100 * w['e_best']:.1f} % | "
                     f"{100 * m['efficiency_improvement']:.1f} % | {100 * m['efficiency_per_robot_best']:.1f} % |")
            L.append("")
            above = [r for r in ran if r["e_best"] > 1.0]
            if above:
                L.append(f"{len(above)} rows are above 100 % against the best single plan; the sweep flags each and "
                         "passes it only when the one headland turn the pair saves accounts for it (with P swaths one "
                         "tractor turns P - 1 times, the pair P - 2 times in total):")
                L.append("")
                for r in above:
                    L.append(f"- {r['row_length']:.1f} m rows, {r['swaths']} swaths, {r['model']}, {r['order']}, seed "
                             f"{r['seed']}: E_w {100 * r['e_best']:.1f} %; {r.get('explanation', '')}")
                L.append("")
    L.append("## Why we differ")
    L.append("")
    L.append(NOTES.strip())
    L.append("")
    open(doc, "w").write("\n".join(L))


def main(argv=None):
    p = argparse.ArgumentParser(prog="scripts/reproduce", description=__doc__.split("\n\n")[0])
    p.add_argument("--batch", required=True, help="the tractor_coop_batch binary (scripts/reproduce without it: build the workspace, use its own)")
    p.add_argument("--out", default=os.path.join(REPO, "catkin_ws", "build", "reproduce"),
                   help="run outputs (metrics.json, timeseries.csv, PNGs)")
    p.add_argument("--doc", default=os.path.join(REPO, "docs", "reproduction.md"), help="the report to write")
    p.add_argument("--no-plots", action="store_true", help="skip the PNGs")
    a = p.parse_args(argv)
    if not os.access(a.batch, os.X_OK):
        log("error: no tractor_coop_batch at %s" % a.batch)
        return 1
    os.makedirs(a.out, exist_ok=True)
    if not run_all(a.batch, a.out, not a.no_plots):
        return 1
    log("writing %s" % a.doc)
    write_report(a.out, a.doc)
    log("done: %s" % a.doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())

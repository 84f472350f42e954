#!/usr/bin/python3
"""Ties one scripts/run report folder together and prints its summary.

usage: report.py OUT
OUT holds the two-tractor run (metrics.json, timeseries.csv, run_info.json, run.bag,
candump_rt1.log, candump_rt2.log, link.lcmlog), OUT/single/ the single-tractor baseline and
OUT/batch/ the batch simulator's run of the same scenario. Fills E_w (efficiency improvement)
into OUT/metrics.json from the baseline, draws the plots (scripts/lib/plot_run.py), writes
OUT/report.md and prints the summary. Exit 1 when the two-tractor run failed or collided.
A single-mode report folder (no OUT/single) is summarised alone.
"""
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def num(v, fmt="{:.1f}", none="n/a"):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return none
    return fmt.format(v)


def size(path):
    if not os.path.isfile(path):
        return None
    n = os.path.getsize(path)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024.0


def lines(path):
    try:
        with open(path, "rb") as f:
            return sum(1 for _ in f)
    except OSError:
        return None


def plot(run_dir, title):
    r = subprocess.run([sys.executable, os.path.join(HERE, "plot_run.py"), run_dir, "--title", title],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(f"report.py: plotting {run_dir} failed: {r.stderr.strip()}", file=sys.stderr)
        return False
    return True


def waits(m):
    return {t["id"]: t.get("wait_per_turn", []) for t in m.get("tractors", [])}


def snapshot_section(out, pair):
    """report.md lines showing the offscreen rviz pictures of the headland turns (OUT/snapshots/*.json
    from coop_snapshot), each with its caption; [] when the run took none."""
    folder = os.path.join(out, "snapshots")
    metas = []
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        m = load(os.path.join(folder, name)) if name.endswith(".json") else None
        # The tool's sidecars only (NAME.json beside NAME.png), not other JSON someone put there.
        if m and m.get("event") == "turn" and m.get("file") == name[:-5] + ".png" and os.path.isfile(os.path.join(folder, m["file"])):
            metas.append(m)
    if not metas:
        return []
    metas.sort(key=lambda m: m["stamp"])
    R = ["## Headland turns (offscreen rviz snapshots)", ""]
    turn_tractors = sorted({m["turn_tractor"] for m in metas})
    expected = {t["id"]: len(t.get("wait_per_turn", [])) for t in pair.get("tractors", [])}
    R.append("Rendered by `coop_snapshot` (config/rviz/coop.rviz, Xvfb + Mesa) from its buffer of the run at "
             "the stamp named in each caption: the first instant the markers show the tractor at mid-turn "
             "(T_F 5). Colours: RT1 red, RT2 blue, tillers orange; zones green / yellow / red by their distance "
             "to the limit; swaths slate pending, cyan in work, brown done.")
    for tid in turn_tractors:
        got = sum(1 for m in metas if m["turn_tractor"] == tid)
        if tid in expected and got != expected[tid]:
            R.append("")
            R.append(f"**{got} of {expected[tid]} of {tid.upper()}'s turns have a snapshot** "
                     "(see the coop_snapshot log under ROS_HOME).")
    R.append("")
    for m in metas:
        tr = m.get("tractors", {})
        states = ", ".join(f"{tid.upper()} T_F {t.get('turn_state')}" + (" held" if t.get("stopped") else "")
                           for tid, t in sorted(tr.items()))
        safety = m.get("safety") or {}
        zone = (f"{safety.get('model')} zones {num(safety.get('zone_distance'), '{:.2f}')} m apart "
                f"(limit {num(safety.get('zone_limit'), '{:g}')} m), antennas {num(safety.get('antenna_distance'), '{:.1f}')} m"
                if safety else "no safety status")
        caption = f"Turn {m['turn']} ({m['turn_tractor'].upper()}), sim time {m['stamp']:.1f} s: {states}; {zone}"
        R.append(f"![{caption}](snapshots/{m['file']})")
        R.append("")
        R.append(f"*{caption}*")
        R.append("")
    return R


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = os.path.abspath(sys.argv[1])
    pair = load(os.path.join(out, "metrics.json"))
    if pair is None:
        sys.exit(f"report.py: {out}/metrics.json missing or unreadable")
    info = load(os.path.join(out, "run_info.json")) or {}
    single_dir = os.path.join(out, "single")
    single = load(os.path.join(single_dir, "metrics.json"))
    single_info = load(os.path.join(single_dir, "run_info.json")) or {}
    batch = load(os.path.join(out, "batch", "metrics.json"))
    formation = pair.get("mode") == "formation"

    # E_w = T_one / T_two - 1 from this report's own single-tractor run.
    if formation and single is not None and not single.get("failure") and pair.get("total_time"):
        pair["single_total_time"] = single["total_time"]
        pair["efficiency_improvement"] = single["total_time"] / pair["total_time"] - 1.0
        pair["efficiency_per_robot"] = single["total_time"] / (2.0 * pair["total_time"])
        # The best single-tractor plan among the orders the planner offers, timed by the batch
        # simulator (the graph runs only the scenario's own baseline plan).
        if batch is not None and batch.get("best_single_total_time"):
            best = batch["best_single_total_time"]
            pair["best_single_plan"] = batch.get("best_single_plan", "")
            pair["best_single_total_time"] = best
            pair["efficiency_improvement_best"] = best / pair["total_time"] - 1.0
            pair["efficiency_per_robot_best"] = best / (2.0 * pair["total_time"])
        with open(os.path.join(out, "metrics.json"), "w") as f:
            json.dump(pair, f, indent=2)
            f.write("\n")

    plotted = plot(out, pair.get("scenario", "") + " (ROS graph)")
    if single is not None and formation:
        plot(single_dir, single.get("scenario", "") + " (ROS graph)")

    failed = bool(pair.get("failure")) or pair.get("collision", False)
    S = []  # the summary, printed and put in the report
    S.append(f"scenario {pair.get('scenario')} ({pair.get('mode')}, {pair.get('safety_model') or '-'} zones, "
             f"{pair.get('pass_order')} order, seed {pair.get('seed')}): "
             + ("FAILED: " + pair["failure"] if pair.get("failure") else "completed"))
    S.append(f"total time: {num(pair.get('total_time'))} s ({num((pair.get('total_time') or 0) / 60.0, '{:.2f}')} min)"
             + (f", single tractor {num(single.get('total_time'))} s ({num(single.get('total_time') / 60.0, '{:.2f}')} min)"
                if formation and single else ""))
    if formation:
        S.append(f"efficiency improvement E_w = T_one / T_two - 1: {num(pair.get('efficiency_improvement'), '{:.1%}')}, "
                 f"per robot T_one / (N T_two): {num(pair.get('efficiency_per_robot'), '{:.1%}')} "
                 "(against this report's single run)")
        if pair.get("best_single_total_time"):
            S.append(f"against the best single-tractor plan ({pair.get('best_single_plan')}, "
                     f"{num(pair['best_single_total_time'])} s in the batch simulator): "
                     f"E_w = {num(pair.get('efficiency_improvement_best'), '{:.1%}')}, "
                     f"per robot = {num(pair.get('efficiency_per_robot_best'), '{:.1%}')}")
        for tid, w in waits(pair).items():
            t = next(x for x in pair["tractors"] if x["id"] == tid)
            S.append(f"{tid} waits per turn [s]: " + ", ".join(num(x) for x in w)
                     + f" (mean {num(t.get('mean_wait_per_turn'))} s, total held {num(t.get('total_wait'))} s, "
                     f"{t.get('stops')} stops)")
        S.append(f"minimum distances: robots (GNSS antennas) {num(pair.get('min_antenna_distance'), '{:.2f}')} m "
                 f"at {num(pair.get('min_antenna_distance_time'), '{:.0f}')} s, {pair.get('safety_model')} zones "
                 f"{num(pair.get('min_zone_distance'), '{:.2f}')} m at {num(pair.get('min_zone_distance_time'), '{:.0f}')} s"
                 + ("" if pair.get("safety_model") == "rectangle"
                    else f", rectangles {num(pair.get('min_rect_distance'), '{:.2f}')} m")
                 + f" (limit {num(pair.get('zone_limit'), '{:g}')} m); "
                 + ("COLLISION" if pair.get("collision") else "no collision"))
    for t in pair.get("tractors", []):
        S.append(f"{t['id']} lateral error RMS: passes {num(t.get('lateral_rms_pass') * 100, '{:.1f}')} cm, "
                 f"turns {num(t.get('lateral_rms_turn') * 100, '{:.1f}')} cm; turn time "
                 f"{num(t.get('turn_time_mean'))} s (driving {num(t.get('turn_drive_time_mean'))} s)")
    S.append(f"coverage: {'every swath once' if pair.get('coverage_ok') else 'NOT every swath once: ' + str(pair.get('swath_coverage'))}")
    rtf = info.get("real_time_factor")
    S.append(f"real-time factor: {num(rtf)}x ({num(info.get('sim_time'), '{:.0f}')} s of sim time in "
             f"{num(info.get('wall_time'))} s wall)"
             + (f"; single run {num(single_info.get('real_time_factor'))}x" if single_info else ""))
    if batch is not None and batch.get("total_time"):
        dt_pct = (pair["total_time"] / batch["total_time"] - 1.0) * 100.0
        line = f"batch simulator, same scenario and seed: total {num(batch['total_time'])} s (ROS graph {dt_pct:+.1f} %)"
        if formation:
            bw = waits(batch)
            pw = waits(pair)
            diffs = [abs(a - b) for tid in pw for a, b in zip(pw[tid], bw.get(tid, []))]
            if diffs:
                line += f", largest per-turn wait difference {max(diffs):.1f} s"
            line += f", E_w {num(batch.get('efficiency_improvement'), '{:.1%}')}"
        S.append(line)
    S.append(f"report: {os.path.join(out, 'report.md')}")

    # report.md
    R = [f"# Field job report: {pair.get('scenario')}", ""]
    R.append("The job ran through the whole ROS graph (stub ECUs on loopback CAN buses, navigators, the "
             "authenticated LCM link, the cooperation server) on the lock-step sim clock; "
             "`scripts/run` wrote this folder. Definitions of every figure: docs/simulator.md; the run "
             "itself: docs/main_job.md.")
    R.append("")
    R.append("## Summary")
    R.append("")
    R += ["    " + s for s in S]
    R.append("")
    if formation and batch is not None:
        R.append("## ROS graph against the batch simulator")
        R.append("")
        R.append("| figure | ROS graph | batch simulator |")
        R.append("|---|---|---|")
        R.append(f"| total time [s] | {num(pair.get('total_time'))} | {num(batch.get('total_time'))} |")
        for tid in waits(pair):
            R.append(f"| {tid} waits per turn [s] | {', '.join(num(x) for x in waits(pair)[tid])} | "
                     f"{', '.join(num(x) for x in waits(batch).get(tid, []))} |")
        for key, fmt in (("min_antenna_distance", "{:.2f}"), ("min_zone_distance", "{:.2f}"),
                         ("min_rect_distance", "{:.2f}"), ("efficiency_improvement", "{:.1%}")):
            R.append(f"| {key} | {num(pair.get(key), fmt)} | {num(batch.get(key), fmt)} |")
        R.append(f"| collision | {pair.get('collision')} | {batch.get('collision')} |")
        R.append("")
    if plotted:
        R.append("## Plots (this run)")
        R.append("")
        for name, what in (("distance.png", "robot (antenna) distance and zone distance"),
                           ("velocity.png", "speeds"), ("trajectory.png", "trajectories over the field")):
            if os.path.isfile(os.path.join(out, name)):
                R.append(f"![{what}]({name})")
                R.append("")
        if formation and os.path.isfile(os.path.join(single_dir, "trajectory.png")):
            R.append("Single-tractor baseline:")
            R.append("")
            R.append("![single-tractor trajectory](single/trajectory.png)")
            R.append("")
    R += snapshot_section(out, pair)
    R.append("## Files")
    R.append("")
    R.append("| file | what |")
    R.append("|---|---|")
    entries = [("metrics.json", "all metrics of the run (E_w filled in from the single run)"),
               ("timeseries.csv", "sampled every 0.5 s: poses, speeds, T_F, holds, distances"),
               ("run_info.json", "sim time, wall time, real-time factor"),
               ("run.bag", "rosbag: states, commands, tf, markers, safety status, clock"),
               ("candump_rt1.log", "RT1's CAN bus, candump format (log2long reads it)"),
               ("candump_rt2.log", "RT2's CAN bus, candump format"),
               ("link.lcmlog", "the LCM link's traffic (link_recorder, LCM log format; authenticated envelopes)"),
               ("scenario.yaml", "the scenario exactly as the nodes loaded it"),
               ("roslaunch.log", "the launch's console output"),
               ("snapshots/", "offscreen rviz pictures of the headland turns, PNG + JSON (view, poses, states, safety status)"),
               ("single/", "the single-tractor baseline run, same files"),
               ("batch/", "the batch simulator's run of the same scenario")]
    for name, what in entries:
        p = os.path.join(out, name)
        if name.endswith("/"):
            if os.path.isdir(p):
                R.append(f"| [{name}]({name}) | {what} |")
            continue
        if not os.path.isfile(p):
            R.append(f"| {name} | MISSING: {what} |")
            continue
        extra = size(p)
        if name.startswith("candump"):
            extra += f", {lines(p)} frames"
        R.append(f"| [{name}]({name}) | {what} ({extra}) |")
    R.append("")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(R))

    print("\n".join(S))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

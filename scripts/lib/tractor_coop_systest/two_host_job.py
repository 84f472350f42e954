"""Checking side of test/two_host_job_test.sh (link loss during a headland turn, two hosts, full stack).

`agent rt1|rt2 FILE`: a rospy node inside one tractor's namespace (its own roscore, sim time). For
every ground-truth pose of its tractor it appends one sample line (CLOCK_MONOTONIC time, which is the
same in every network namespace, the host's sim stamp, true pose, true speed from ecu/status, the
navigator's state, skips taken, and on RT2 the server's coop step), plus the commands, the link state
and (RT2) the server's safety status as JSON lines.

`check ...`: runs outside the namespaces: polls both files with timeouts, takes the veth down and up,
merges both hosts' samples on the monotonic clock, runs `tractor_coop_job record` (the core
RunRecorder) over them and writes JUnit XML.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

from check_util import EventLog, Events, agent_or_check, finish_report, run_case, wait_for
from fault_harness import Report
from tractor_coop_systest import vehicle


# ---------------------------------------------------------------- agent (inside a namespace)
def agent(side, path):
    import rospy
    from geometry_msgs.msg import PoseStamped
    from std_msgs.msg import String
    from tractor_coop_msgs.msg import CoopCommand, EcuStatus, SafetyStatus, TractorState

    rospy.init_node("two_host_job_agent_" + side, disable_signals=False)
    log = EventLog(path)
    latest = {"v": 0.0, "state": None, "skips": 0, "last_skip": False, "step": 0}

    def on_truth(m):
        q = m.pose.orientation
        s = latest["state"]
        log("s", sim=m.header.stamp.to_sec(), x=m.pose.position.x, y=m.pose.position.y,
            yaw=2.0 * math.atan2(q.z, q.w), v=latest["v"], have_state=s is not None,
            tf=s.turn_state if s else 0, pass_index=s.pass_index if s else 0,
            seg=s.segment_index if s else -1, stopped=bool(s.stopped) if s else True,
            done=bool(s.route_done) if s else False, lat=s.lateral_error if s else 0.0,
            skips=latest["skips"], step=latest["step"], status=s.status if s else "")

    def on_state(m):
        latest["state"] = m

    def on_ecu(m):
        latest["v"] = m.speed

    def on_cmd(m):
        # A skip (T_F 7 -> 8) is acted on only in T_F 7: count rising edges there (as metrics_recorder).
        s = latest["state"]
        if m.skip_turn_step and not latest["last_skip"] and s is not None and s.turn_state == 7:
            latest["skips"] += 1
        latest["last_skip"] = m.skip_turn_step
        log("cmd", stop=m.stop, reason=m.reason)

    def on_safety(m):
        latest["step"] = m.coop_step
        log("safety", zone=m.zone_distance if math.isfinite(m.zone_distance) else None, step=m.coop_step,
            link_ok=m.link_ok)

    ns = "/" + side
    rospy.Subscriber(ns + "/state", TractorState, on_state, queue_size=50)
    rospy.Subscriber(ns + "/ecu/status", EcuStatus, on_ecu, queue_size=50)
    rospy.Subscriber(ns + "/ground_truth/pose", PoseStamped, on_truth, queue_size=100)
    rospy.Subscriber(ns + "/coop/command", CoopCommand, on_cmd, queue_size=100)
    rospy.Subscriber(ns + "/link_state", String, lambda m: log("link", state=m.data), queue_size=20)
    if side == "rt2":
        rospy.Subscriber(ns + "/safety_status", SafetyStatus, on_safety, queue_size=100)
    log("agent_up")
    rospy.spin()


# ---------------------------------------------------------------- checker (outside)
def check(a):
    import yaml
    ev = {"rt1": Events(os.path.join(a.dir, "events_rt1.jsonl")),
          "rt2": Events(os.path.join(a.dir, "events_rt2.jsonl"))}
    report = Report("two_host_job_test", a.out)
    figures = {"rate": a.rate}
    t_start = time.monotonic()
    ctx = {}

    def case(name, fn):
        return run_case(report, name, fn)

    def link_state(side, after=-1e18):
        e = [x for x in ev[side].of("link", after)]
        return e[-1]["state"] if e else None

    def sample(side):
        return ev[side].last("s")

    def up():
        wait_for(lambda: link_state("rt1") == "healthy" and link_state("rt2") == "healthy", 90.0,
                 lambda: "both links healthy (RT1 %s, RT2 %s)" % (link_state("rt1"), link_state("rt2")), period=0.05)
        wait_for(lambda: all(sample(s) and sample(s)["have_state"] for s in ev), 30.0, "samples from both hosts",
                 period=0.05)
        figures["hosts_up_after_s"] = time.monotonic() - t_start

    def turning():
        def both_turning():
            s1, s2 = sample("rt1"), sample("rt2")
            return s1 and s2 and s1["tf"] > 0 and s2["tf"] > 0 and not s1["done"] and not s2["done"]
        wait_for(both_turning, 90.0, "both tractors in the headland turn (T_F > 0)", period=0.05)
        # Cut while both move if that comes within 3 s (both turn and move together in this job).
        try:
            wait_for(lambda: both_turning() and all(abs(sample(s)["v"]) > 0.05 for s in ev), 3.0, "both moving",
                     period=0.05)
        except AssertionError:
            pass
        for s in ev:
            x = sample(s)
            figures[s + "_tf_at_cut"] = x["tf"]
            figures[s + "_speed_at_cut"] = x["v"]

    def down_and_stop():
        scen = yaml.safe_load(open(a.scenario))
        tractors = {s: scen["tractors"][s] for s in ev}  # tractor config files
        params = {s: vehicle.figures(tractors[s]) for s in ev}  # the core's vehicle parameters, SI
        nav_period = float(scen.get("sim", {}).get("nav_period", 0.1))
        t_down = time.monotonic()
        ctx["t_down"] = t_down
        subprocess.check_call(["ip", "-n", a.ns1, "link", "set", a.veth1, "down"])
        stop_at, bounds = {}, {}

        def stopped_since(side):
            xs = ev[side].of("s", t_down)
            if not xs or xs[-1]["v"] != 0.0:
                return None
            i = len(xs) - 1
            while i > 0 and xs[i - 1]["v"] == 0.0:
                i -= 1
            return xs[i]["t"]

        def bound(side):
            # Watchdog 0.5 s (wall) after the last heartbeat heard, which left <= one heartbeat period
            # (0.1 s) before the cut; then in sim time: the link stop's repeat period (0.1 s), one
            # navigator cycle, the plant's dead time and the braking from the fastest speed since the cut;
            # plus 0.5 s of wall-time scheduling slack on the loaded 2-core machine.
            vmax = max([abs(x["v"]) for x in ev[side].of("s", t_down)] or [0.0])
            p = params[side]
            # the core's plant from a zero command at vmax to its standstill (it zeroes below 0.01 m/s)
            sim_part = 0.1 + nav_period + p["dead_time"] + vehicle.stop_time(tractors[side], vmax, 0.01)
            return 0.5 + 0.1 + sim_part / a.rate + 0.5, vmax

        deadline = t_down + 12.0
        while time.monotonic() < deadline and len(stop_at) < 2:
            for s in ev:
                if s not in stop_at:
                    t = stopped_since(s)
                    if t is not None:
                        stop_at[s] = t
            time.sleep(0.05)
        for s in ev:
            bounds[s], vmax = bound(s)
            figures[s + "_stop_bound_s"] = round(bounds[s], 3)
            figures[s + "_max_speed_after_cut"] = vmax
        # Keep the link down ~3 s, and at least 1 s of wall time (rate x 1 s of sim) after both stopped.
        t_hold = max(t_down + 3.0, max(stop_at.values() or [t_down]) + 1.0)
        while time.monotonic() < min(t_hold, t_down + 15.0):
            time.sleep(0.05)
        ctx["stop_at"] = stop_at
        for s in ev:
            assert s in stop_at, "%s still moving %.1f s after the cut (last true speed %.3f m/s)" % (
                s, time.monotonic() - t_down, sample(s)["v"])
            figures[s + "_stopped_after_s"] = round(stop_at[s] - t_down, 3)
            lost = ev[s].of("link", t_down)
            assert any(e["state"] == "lost" for e in lost), s + " never reported the link lost"
            figures[s + "_link_lost_after_s"] = round(next(e["t"] for e in lost if e["state"] == "lost") - t_down, 3)
            stops = [e for e in ev[s].of("cmd", t_down) if e["stop"]]
            assert stops, s + " was never commanded to stop"
            figures[s + "_stop_reason"] = stops[0]["reason"]
        for s in ev:
            assert stop_at[s] - t_down <= bounds[s], "%s stopped %.2f s after the cut (bound %.2f s)" % (
                s, stop_at[s] - t_down, bounds[s])

    def stays_stopped():
        t_up = time.monotonic()
        ctx["t_up"] = t_up
        figures["link_down_for_s"] = round(t_up - ctx["t_down"], 3)
        for s in ev:
            xs = ev[s].of("s", ctx["stop_at"][s], t_up)
            assert len(xs) >= 5, "%s: only %d samples while stopped" % (s, len(xs))
            moving = [x for x in xs if x["v"] != 0.0]
            drift = max(math.hypot(x["x"] - xs[0]["x"], x["y"] - xs[0]["y"]) for x in xs)
            figures[s + "_stopped_for_s"] = round(t_up - ctx["stop_at"][s], 3)
            assert not moving, "%s moved while the link was down: %.3f m/s" % (s, moving[0]["v"])
            assert drift < 0.01, "%s drifted %.3f m while the link was down" % (s, drift)
            assert link_state(s) != "healthy", s + " link healthy while the veth was down"

    def resume():
        t_up = ctx["t_up"]
        subprocess.check_call(["ip", "-n", a.ns1, "link", "set", a.veth1, "up"])
        for ns, dev in ((a.ns1, a.veth1), (a.ns2, a.veth2)):  # a downed link drops its route
            subprocess.check_call(["ip", "-n", ns, "route", "replace", "224.0.0.0/4", "dev", dev])
        for s in ev:
            h = wait_for(lambda: next((e for e in ev[s].of("link", t_up) if e["state"] == "healthy"), None), 15.0,
                         s + " link healthy again", period=0.05)
            figures[s + "_link_healthy_after_s"] = round(h["t"] - t_up, 3)
        for s in ev:
            m = wait_for(lambda: next((x for x in ev[s].of("s", t_up) if abs(x["v"]) > 0.05), None), 30.0,
                         s + " moving again", period=0.05)
            figures[s + "_moving_after_s"] = round(m["t"] - t_up, 3)
            released = [e for e in ev[s].of("cmd", t_up) if not e["stop"]]
            assert released, s + " never released after the link returned"

    def completes():
        wait_for(lambda: all(sample(s)["done"] for s in ev), 120.0, "both routes done", period=0.2)
        figures["job_done_after_s"] = round(time.monotonic() - t_start, 1)
        for s in ev:
            xs = ev[s].of("s")
            xs = [x for x in xs if x["have_state"]]
            first = next(x for x in xs if abs(x["v"]) > 0.05)
            done = next(x for x in xs if x["done"])
            achieved = (done["sim"] - first["sim"]) / (done["t"] - first["t"])
            figures[s + "_real_time_factor"] = round(achieved, 2)
            # Both clocks must run at the rate: the link, the watchdog and the server's arrival times are
            # wall time, so a host that fell behind would see the other tractor move faster.
            assert achieved >= 0.8 * a.rate, "%s's clock ran at %.2fx, not %.1fx" % (s, achieved, a.rate)

    def metrics():
        # RT2's samples (its sim clock) drive the rows; RT1's latest sample by the monotonic clock joins each.
        r1 = [x for x in ev["rt1"].of("s") if x["have_state"]]
        r2 = [x for x in ev["rt2"].of("s") if x["have_state"]]
        rows, j, last_sim = [], -1, None
        for x in r2:
            while j + 1 < len(r1) and r1[j + 1]["t"] <= x["t"]:
                j += 1
            if j < 0 or (last_sim is not None and x["sim"] <= last_sim):
                continue
            last_sim = x["sim"]
            rows.append((x, r1[j]))
        assert rows, "no overlapping samples"
        path = os.path.join(a.dir, "samples.csv")
        cols = ["x", "y", "yaw", "v", "tf", "pass_index", "seg", "held", "done", "lat", "skips"]
        with open(path, "w") as f:
            f.write("t," + ",".join("rt1_" + c for c in cols) + "," + ",".join("rt2_" + c for c in cols) + ",coop_step\n")
            t0 = rows[0][0]["sim"]
            for x2, x1 in rows:
                cells = ["%.4f" % (x2["sim"] - t0)]
                for x in (x1, x2):
                    held = 1 if (x["stopped"] and not x["done"]) else 0
                    cells += ["%.6f" % x["x"], "%.6f" % x["y"], "%.6f" % x["yaw"], "%.6f" % x["v"], str(x["tf"]),
                              str(x["pass_index"]), str(max(x["seg"], 0)), str(held), str(int(x["done"])),
                              "%.6f" % x["lat"], str(x["skips"])]
                cells.append(str(x2["step"]))
                f.write(",".join(cells) + "\n")
        res = subprocess.run([a.job_tool, "record", a.scenario, path, a.dir], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=60)
        print("tractor_coop_job record:", res.stdout.strip(), flush=True)
        # 1 = a collision or an incomplete run: metrics.json says which (asserted below).
        assert res.returncode in (0, 1), "tractor_coop_job record failed: " + res.stdout
        m = json.load(open(os.path.join(a.dir, "metrics.json")))
        for k in ("min_zone_distance", "min_zone_distance_both_moving", "min_antenna_distance", "total_time"):
            figures[k] = m[k]
        figures["swath_coverage"] = m["swath_coverage"]
        figures["merged_samples"] = len(rows)
        zs = [e["zone"] for e in ev["rt2"].of("safety") if e["zone"] is not None]
        figures["server_min_zone_distance"] = min(zs) if zs else None
        assert m["failure"] == "", m["failure"]
        assert not m["collision"], "collision: min zone distance %s m" % m["min_zone_distance"]
        assert m["min_zone_distance"] is not None and m["min_zone_distance"] > 0.0, m["min_zone_distance"]
        assert m["coverage_ok"] and m["swath_coverage"] and all(c == 1 for c in m["swath_coverage"]), (
            "swath coverage %s" % m["swath_coverage"])

    ok = case("both_hosts_up_link_healthy", up)
    ok = ok and case("both_tractors_in_headland_turn", turning)
    ok = ok and case("veth_down_both_stop_within_bound", down_and_stop)
    ok = ok and case("both_stay_stopped_while_link_down", stays_stopped)
    if "t_down" in ctx and "t_up" not in ctx:  # never leave the link down for the rest of the run
        ctx["t_up"] = time.monotonic()
    ok = (case("veth_up_both_resume", resume) if "t_down" in ctx else False) and ok
    ok = ok and case("job_completes_on_both", completes)
    ok and case("no_collision_every_swath_once", metrics)
    figures["test_wall_s"] = round(time.monotonic() - t_start, 1)
    return finish_report(report, figures, 7)


def main():
    p = argparse.ArgumentParser()
    for name in ("--out", "--dir", "--ns1", "--ns2", "--veth1", "--veth2", "--job-tool", "--scenario"):
        p.add_argument(name, required=True)
    p.add_argument("--rate", type=float, required=True)
    return agent_or_check(agent, check, p)


if __name__ == "__main__":
    sys.exit(main())

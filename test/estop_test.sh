#!/usr/bin/env bash
# Emergency stop in the full two-tractor stack (docs/faults.md), on the short job
# config/scenarios/test_short_pair.yaml through launch/sim_pair.launch (scripts/lib/fault_harness.py):
#  - before: /diagnostics carries CAN (both navigators), ECU (both stubs), link (client and the
#    server's side) and cooperation, all OK;
#  - mid-pass, the operator publishes an e-stop on RT2 only (/rt2/estop): both tractors' ground-truth
#    speeds reach 0 within the braking time v / max_decel (+ one navigator and ECU cycle) from each
#    tractor's own latch, RT1 latching within 1 s of sim time after RT2 (over the authenticated
#    link), both report "emergency stop", /diagnostics says so (ERROR);
#  - they stay still for 20 s of sim time (no resume by silence), and through a link outage (RT1's
#    link client frozen with SIGSTOP until both watchdogs declare the link lost, then SIGCONT);
#  - the explicit resume is published on RT1 only (/rt1/estop_resume): both move again;
#  - the other direction on RT1's second pass: an e-stop on RT1 only (/rt1/estop) latches RT2 over
#    the link and stops both, they stay still, a resume on RT2 only (/rt2/estop_resume) releases both;
#  - the job completes, no collision, every swath covered once (metrics.json).
# Usage: estop_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" estop_test

exec /usr/bin/python3 - "$OUT" "$REPO" <<'PY'
import os
import signal
import sys
import time

out_file, repo = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(repo, "scripts", "lib"))
import yaml  # noqa: E402
from fault_harness import Abort, PairRun, Report, run_test  # noqa: E402

HOLD_S = 20.0         # sim seconds both must stay still while e-stopped
LOCAL_LATENCY = 0.2   # s sim: navigator tick (0.1 s) + ECU cycle (0.05 s) + ground-truth sampling
# RT2's latch -> RT1's latch: RT2 navigator tick + server cycle + LCM + link client + RT1 navigator
# tick. The LCM hop takes wall time while the lock-step clock runs as fast as the participants keep
# up (the link client is no participant), so in sim seconds it grows with the real-time factor:
# 0.3 s of cycles plus 0.7 s allowance (50 ms of wall time at 14x).
RELAY_LATENCY = 1.0


def max_decel(rt):
    with open(os.path.join(repo, "config", "tractors", rt + ".yaml")) as f:
        return float(yaml.safe_load(f)["vehicle"]["max_decel"])


def diag_levels(run, since_wall):
    """{status name: latest level} of /diagnostics after since_wall (call under the lock)."""
    latest = {}
    for w, arr in run.extra.get("/diagnostics", []):
        if w < since_wall:
            continue
        for st in arr.status:
            latest[st.name] = (st.level, st.message)
    return latest


def find(levels, *words):
    """The (name, level, message) of the first status whose name holds every word."""
    for name, (level, msg) in sorted(levels.items()):
        if all(w in name for w in words):
            return name, level, msg
    return None


def standstill_after(run, rt, since, timeout=30.0):
    """Sim time of rt's first ground-truth standstill after `since` (PairRun.stop_after), polled for
    up to `timeout` wall seconds; None when it did not come to stand."""
    end = time.monotonic() + timeout
    while True:
        t_stop = run.stop_after(rt, since, eps=0.02, hold=1.0)
        if t_stop is not None or time.monotonic() >= end:
            return t_stop
        run.wait_for(lambda: False, 0.2)  # polling the recorded ground truth


def resume_and_release(run, resume_pub, prefix="", where=""):
    """An operator resume on resume_pub; the cases <prefix><rt>_released: each tractor stops
    reporting the e-stop within 30 s. Returns the sim time of the resume."""
    from tractor_coop_msgs.msg import EmergencyStopResume
    r = EmergencyStopResume()
    r.source = "estop_test operator"
    resume_pub.publish(r)
    t_resume = run.sim_now()
    for rt in run.TRACTORS:
        ok = run.wait_for(lambda rt=rt: run.states[rt] and not run.states[rt][-1][1].status.startswith(
            "emergency stop"), 30.0)
        run.report.check("%s%s_released" % (prefix, rt), ok, "%s still reports the e-stop 30 s after the resume%s" % (
            rt, where))
    return t_resume


def body(run):
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import String
    from tractor_coop_msgs.msg import EmergencyStop, EmergencyStopResume, EmergencyStopState
    rep = run.report
    run.start()
    run.subscribe("/diagnostics", DiagnosticArray)
    for rt in run.TRACTORS:
        run.subscribe("/%s/estop_state" % rt, EmergencyStopState)
    run.subscribe("/rt2/link_state", String)
    # Connected before they are needed: the first message must not wait for the connection.
    pub = run.publisher("/rt2/estop", EmergencyStop)
    resume = run.publisher("/rt1/estop_resume", EmergencyStopResume)
    pub_rt1 = run.publisher("/rt1/estop", EmergencyStop)
    resume_rt2 = run.publisher("/rt2/estop_resume", EmergencyStopResume)

    # ---- diagnostics while working -----------------------------------------------------------
    run.wait_mid_pass("rt2", fraction=0.3)
    wall0 = time.monotonic()
    expected_ok = [("CAN", "rt1", "navigator"), ("CAN", "rt2", "navigator"), ("ECU", "rt1"), ("ECU", "rt2"),
                   ("link rt1 -> rt2",), ("link rt2 -> rt1",), ("cooperation",)]
    run.wait_for(lambda: all(find(diag_levels(run, wall0), *w) for w in expected_ok), 20.0)
    with run.lock:
        levels = diag_levels(run, wall0)
    for words in expected_ok:
        f = find(levels, *words)
        rep.check("diag_ok_" + "_".join(w.replace(" ", "").replace(">", "") for w in words),
                  f is not None and f[1] == 0, "status %s: %r (seen: %s)" % (words, f, sorted(levels)))

    # ---- e-stop on RT2 only, mid-pass, both moving -------------------------------------------
    ok = run.wait_for(lambda: all(run.truth[rt] and run.speed_at(rt, len(run.truth[rt]) - 1) > 0.6
                                  for rt in run.TRACTORS), 60.0)
    if not rep.check("both_moving", ok, "both tractors not driving > 0.6 m/s within 60 s"):
        raise Abort()
    with run.lock:
        v0 = {rt: run.speed_at(rt, len(run.truth[rt]) - 1) for rt in run.TRACTORS}
    m = EmergencyStop()
    m.source = "estop_test operator"
    m.reason = "mid-pass e-stop"
    pub.publish(m)
    # The e-stop's time: when RT2's navigator latched it (its estop_state stamp, exact sim time);
    # RT1's figure includes the relay over the link from there.
    engaged = lambda: [e for _, e in run.extra["/rt2/estop_state"] if e.engaged]  # noqa: E731
    if not rep.check("rt2_latches", run.wait_for(lambda: engaged(), 30.0), "no engaged estop_state from rt2"):
        raise Abort()
    with run.lock:
        t0 = engaged()[0].engaged_at.to_sec()
    rep.measure("estop_sim_time", t0, "s sim")
    stops = {}
    for rt in run.TRACTORS:
        run.wait_for(lambda rt=rt: run.states[rt] and run.states[rt][-1][1].status.startswith("emergency stop"), 30.0)
        t_stop = standstill_after(run, rt, t0)
        stops[rt] = t_stop
        # This tractor's own latch (its navigator's estop_state stamp): braking is asserted from it,
        # the relay (RT1) separately.
        with run.lock:
            own = [e for _, e in run.extra["/%s/estop_state" % rt] if e.engaged]
        latch = own[0].engaged_at.to_sec() if own else None
        if rt == "rt1":
            ok = latch is not None and latch - t0 <= RELAY_LATENCY
            if latch is not None:
                rep.measure("rt1_relay_latency", latch - t0, "s sim (RT2's latch -> RT1's, over the link)")
            rep.check("rt1_latched_through_the_link", ok, "RT1 latched %s s after RT2 (bound %.1f s)" % (
                None if latch is None else "%.2f" % (latch - t0), RELAY_LATENCY))
        bound = v0[rt] / max_decel(rt) + LOCAL_LATENCY
        if t_stop is not None:
            rep.measure("%s_time_to_standstill" % rt, t_stop - t0, "s sim after RT2's latch")
        if t_stop is not None and latch is not None:
            rep.measure("%s_braking_time" % rt, t_stop - latch, "s sim from its own latch at %.2f m/s (bound %.2f s)" % (
                v0[rt], bound))
        rep.check("%s_stops_within_braking_time" % rt, t_stop is not None and latch is not None and t_stop - latch <= bound,
                  "standstill %s s after its latch (bound %.2f s = %.2f m/s / %.2f m/s^2 + %.1f s)" % (
                      None if t_stop is None or latch is None else "%.2f" % (t_stop - latch), bound, v0[rt],
                      max_decel(rt), LOCAL_LATENCY))
        st = run.last_state(rt)
        rep.check("%s_reports_emergency_stop" % rt, st is not None and st.stopped and st.status.startswith("emergency stop"),
                  "state stopped=%r status=%r" % (st and st.stopped, st and st.status))
    if None in stops.values():
        raise Abort()

    # ---- held: 20 s of sim time without movement; diagnostics say e-stop ----------------------
    t_held = max(stops.values())
    wall1 = time.monotonic()
    ok = run.wait_for(lambda: run.clock and run.clock[-1][1] >= t_held + HOLD_S, 120.0)
    rep.check("clock_runs_while_stopped", ok, "sim clock did not advance %.0f s while e-stopped" % HOLD_S)
    for rt in run.TRACTORS:
        again = run.moving_again_after(rt, stops[rt] + 0.5, eps=0.02)
        rep.check("%s_stays_stopped" % rt, again is None or again > t_held + HOLD_S,
                  "moved again at %s s, %.1f s after the stop, without a resume" % (again, (again or 0) - stops[rt]))
    with run.lock:
        levels = diag_levels(run, wall1)
        estop_states = {rt: (run.extra["/%s/estop_state" % rt][-1][1] if run.extra["/%s/estop_state" % rt] else None)
                        for rt in run.TRACTORS}
    for rt in run.TRACTORS:
        e = estop_states[rt]
        rep.check("%s_estop_state_engaged" % rt, e is not None and e.engaged,
                  "estop_state %r" % ((None if e is None else (e.engaged, e.source)),))
        f = find(levels, "emergency stop", rt)
        rep.check("%s_diag_estop_error" % rt, f is not None and f[1] == 2, "navigator e-stop status %r" % (f,))
        f = find(levels, "ECU", rt)
        rep.check("%s_diag_ecu_estop" % rt, f is not None and f[1] == 2 and "emergency" in f[2], "ECU status %r" % (f,))
    f = find(levels, "cooperation")
    rep.check("diag_cooperation_reports_estop", f is not None and f[1] == 2 and "emergency" in f[2],
              "cooperation status %r" % (f,))
    rep.measure("rt1_estop_source", estop_states["rt1"].source if estop_states["rt1"] else "-", "")

    # ---- link loss while e-stopped keeps both stopped -----------------------------------------
    # RT1's link client frozen (SIGSTOP): both link watchdogs declare the link lost; on SIGCONT the
    # link recovers and RT1, still e-stopped, engages RT2's relay again: nothing moves.
    pid = run.node_pid("/rt1/link_client")
    if not rep.check("link_client_pid", pid is not None, "no pid for /rt1/link_client"):
        raise Abort()
    last_link = lambda: run.extra["/rt2/link_state"][-1][1].data if run.extra["/rt2/link_state"] else ""  # noqa: E731
    t_cut = run.sim_now()
    os.kill(pid, signal.SIGSTOP)
    lost = run.wait_for(lambda: last_link() == "lost", 20.0)
    rep.check("link_lost_while_estopped", lost, "server link state %r, not lost, with RT1's client frozen" % last_link())
    run.wait_for(lambda: run.clock and run.clock[-1][1] >= t_cut + 5.0, 60.0)  # 5 s of sim time without the link
    os.kill(pid, signal.SIGCONT)
    healthy = run.wait_for(lambda: last_link() == "healthy", 30.0)
    rep.check("link_recovers", healthy, "server link state %r 30 s after SIGCONT" % last_link())
    t_back = run.sim_now()
    rep.measure("link_outage", t_back - t_cut, "s sim")
    for rt in run.TRACTORS:
        again = run.moving_again_after(rt, stops[rt] + 0.5, eps=0.02)
        st = run.last_state(rt)
        rep.check("%s_stopped_through_link_loss" % rt, again is None and st is not None and
                  st.status.startswith("emergency stop"),
                  "moved at %s s / status %r after the link outage" % (again, st and st.status))

    # ---- explicit resume on RT1 only: both move again, the job completes ----------------------
    t_resume = resume_and_release(run, resume)
    end = time.monotonic() + 60.0
    moving = {}
    while len(moving) < 2 and time.monotonic() < end:
        for rt in run.TRACTORS:
            if rt not in moving:
                t = run.moving_again_after(rt, t_resume, eps=0.1)
                if t is not None:
                    moving[rt] = t
        run.wait_for(lambda: False, 0.2)  # polling the recorded ground truth
    for rt in run.TRACTORS:
        if rt in moving:
            rep.measure("%s_moving_after_resume" % rt, moving[rt] - t_resume, "s sim")
        rep.check("%s_moves_after_resume" % rt, rt in moving, "%s did not move within 60 s of the resume" % rt)
    reverse_direction(run, pub_rt1, resume_rt2, EmergencyStop)
    metrics = run.wait_done(240.0)
    run.check_safe_and_covered(metrics)


def reverse_direction(run, pub, resume, EmergencyStop):
    """The other wire direction: on RT1's second pass an e-stop on RT1 only (/rt1/estop) reaches RT2
    through RT1's state flags over the link, and a resume on RT2 only (/rt2/estop_resume) reaches RT1
    through the server's commands. RT2 may already stand (held by the cooperation): then it must
    simply not move until the resume."""
    rep = run.report
    run.wait_mid_pass("rt1", fraction=0.5, pass_ordinal=1, timeout=120.0)
    with run.lock:
        v0 = {rt: run.speed_at(rt, len(run.truth[rt]) - 1) for rt in run.TRACTORS}
    t_pub = run.sim_now()
    m = EmergencyStop()
    m.source = "estop_test operator"
    m.reason = "second e-stop, on RT1"
    pub.publish(m)

    def latched(rt):
        with run.lock:
            return [e for _, e in run.extra["/%s/estop_state" % rt] if e.engaged and e.engaged_at.to_sec() >= t_pub - 0.5]
    for rt in ("rt1", "rt2"):
        rep.check("second_%s_latches" % rt, run.wait_for(lambda rt=rt: latched(rt), 30.0),
                  "no engaged estop_state from %s after the e-stop on RT1" % rt)
    if not (latched("rt1") and latched("rt2")):
        raise Abort()
    t1, t2 = latched("rt1")[0].engaged_at.to_sec(), latched("rt2")[0].engaged_at.to_sec()
    rep.measure("second_rt2_relay_latency", t2 - t1, "s sim (RT1's latch -> RT2's, over the link)")
    rep.check("second_rt2_latched_through_the_link", t2 - t1 <= RELAY_LATENCY,
              "RT2 latched %.2f s after RT1 (bound %.1f s)" % (t2 - t1, RELAY_LATENCY))
    stops = {}
    for rt, latch in (("rt1", t1), ("rt2", t2)):
        bound = v0[rt] / max_decel(rt) + LOCAL_LATENCY
        t_stop = standstill_after(run, rt, latch - 0.5)
        stops[rt] = t_stop
        braking = None if t_stop is None else max(0.0, t_stop - latch)
        if braking is not None:
            rep.measure("second_%s_braking_time" % rt, braking, "s sim from its latch at %.2f m/s (bound %.2f s)" % (
                v0[rt], bound))
        rep.check("second_%s_stops_within_braking_time" % rt, braking is not None and braking <= bound,
                  "standstill %s s after its latch (bound %.2f s)" % (braking, bound))
    if None in stops.values():
        raise Abort()
    t_held = max(stops.values())
    ok = run.wait_for(lambda: run.clock and run.clock[-1][1] >= t_held + 5.0, 60.0)
    rep.check("second_clock_runs_while_stopped", ok, "sim clock did not advance 5 s while e-stopped")
    for rt in run.TRACTORS:
        again = run.moving_again_after(rt, stops[rt] + 0.5, eps=0.02)
        rep.check("second_%s_stays_stopped" % rt, again is None, "moved again at %s s without a resume" % again)
    t_resume = resume_and_release(run, resume, "second_", " on RT2")
    # RT1 has pass left to drive: it must move again (RT2 may be held by the cooperation behind it).
    ok = run.wait_for(lambda: run.moving_again_after("rt1", t_resume, eps=0.1) is not None, 60.0)
    if ok:
        rep.measure("second_rt1_moving_after_resume", run.moving_again_after("rt1", t_resume, eps=0.1) - t_resume, "s sim")
    rep.check("second_rt1_moves_after_resume_on_rt2", ok, "RT1 did not move within 60 s of the resume on RT2")


report = Report("estop_test", out_file)
run_test(PairRun(report, repo, "estop"), body)
PY

"""The stop switch on the CAN bus stops both tractors (test/bus_estop_test.sh; docs/faults.md, docs/can.md).

On the short pair job (fault_harness.PairRun), mid-pass with both tractors moving, a frame of a
foreign stop switch (All Implements Stop Operations Switch State, PGN 0xFD02, source 0x2A, "stop")
is injected on RT2's loopback CAN bus with `loopback_can send`, as a physical e-stop ECU or an ISOBUS
shortcut button would put it there. Asserted, each with a polled timeout:
  - RT2's ECU stops on the frame itself and RT2's navigator latches with source "CAN 0x2A"; RT1
    latches through the link (the server's relay) within RELAY_LATENCY; both come to a standstill
    within the braking time from their own latch; both report "emergency stop";
  - both stay still HOLD_S s of sim time; a resume while the switch still says stop is refused
    (RT2's latch lists the switch in bus_stop_sources and stays engaged), nothing moves;
  - the switch is released ("permit" from 0x2A): still nothing moves (releasing is not a resume);
  - the documented resume (EmergencyStopResume on /rt1/estop_resume, relayed to RT2) releases both
    and both drive again; the job completes, no collision, every swath once.
"""
import os
import subprocess
import sys
import time

from fault_harness import Abort, PairRun, Report, run_test, tool

SWITCH = 0x2A          # source address of the foreign stop switch
HOLD_S = 10.0          # s sim both must stay still while the switch is in force
LOCAL_LATENCY = 0.2    # s sim: navigator tick + ECU cycle + ground-truth sampling
RELAY_LATENCY = 1.0    # s sim: RT2's latch -> RT1's, over the server and the link (docs/faults.md)


def stop_frame(source, stop, transitions):
    """PGN 0xFD02 as cansend writes it: priority 3, PDU2 broadcast; bytes 0-5 FF, byte 6 the
    permit -> stop transitions of the sender, byte 7 0xFC | state (0 stop, 1 permit; docs/can.md)."""
    return "%08X#FFFFFFFFFFFF%02X%02X" % (0x0CFD0200 | source, transitions & 0xFF, 0xFC | (0 if stop else 1))


def inject(run, rt, frame):
    """Sends one frame on rt's loopback bus (the bus name sim_tractor.launch gives it)."""
    bus = "%s_%s_%d" % (rt, run.name, os.getpid())
    exe = tool("tractor_coop_can", "loopback_can")
    r = subprocess.run([exe, "send", bus, frame], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=30)
    run.report.check("inject_%s" % frame.replace("#", "_"), r.returncode == 0,
                     "loopback_can send %s %s: exit %d: %s" % (bus, frame, r.returncode, r.stdout.strip()))
    if r.returncode != 0:
        raise Abort()


def max_decel(repo, rt):
    import yaml
    with open(os.path.join(repo, "config", "tractors", rt + ".yaml")) as f:
        return float(yaml.safe_load(f)["vehicle"]["max_decel"])


def latches(run, rt):
    """(wall, EmergencyStopState) of rt's navigator so far."""
    with run.lock:
        return list(run.extra.get("/%s/estop_state" % rt, []))


def body(run):
    from tractor_coop_msgs.msg import EmergencyStopResume, EmergencyStopState
    rep = run.report
    run.start()
    for rt in run.TRACTORS:
        run.subscribe("/%s/estop_state" % rt, EmergencyStopState)
    resume_rt1 = run.publisher("/rt1/estop_resume", EmergencyStopResume)
    resume_rt2 = run.publisher("/rt2/estop_resume", EmergencyStopResume)

    run.wait_mid_pass("rt2", fraction=0.3)
    ok = run.wait_for(lambda: all(run.truth[rt] and run.speed_at(rt, len(run.truth[rt]) - 1) > 0.6
                                  for rt in run.TRACTORS), 60.0)
    if not rep.check("both_moving", ok, "both tractors not driving > 0.6 m/s within 60 s"):
        raise Abort()
    with run.lock:
        v0 = {rt: run.speed_at(rt, len(run.truth[rt]) - 1) for rt in run.TRACTORS}

    # ---- the switch says stop on RT2's bus ---------------------------------------------------
    inject(run, "rt2", stop_frame(SWITCH, True, 1))
    source = "CAN 0x%02X" % SWITCH
    engaged = {rt: (lambda rt=rt: [e for _, e in latches(run, rt) if e.engaged]) for rt in run.TRACTORS}
    if not rep.check("rt2_latches_on_the_frame", run.wait_for(lambda: engaged["rt2"](), 30.0),
                     "no engaged estop_state from rt2 within 30 s of the frame"):
        raise Abort()
    first = engaged["rt2"]()[0]
    t0 = first.engaged_at.to_sec()
    rep.measure("switch_latch_sim_time", t0, "s sim")
    rep.check("rt2_latch_source_is_the_switch", first.source == source and "0x%02X" % SWITCH in first.bus_stop_sources,
              "source %r, bus_stop_sources %r (expected %r)" % (first.source, first.bus_stop_sources, source))
    stops = {}
    for rt in run.TRACTORS:
        ok = run.wait_for(lambda rt=rt: engaged[rt](), 30.0)
        latch = engaged[rt]()[0].engaged_at.to_sec() if ok else None
        if rt == "rt1":
            rep.check("rt1_latched_through_the_link", latch is not None and latch - t0 <= RELAY_LATENCY,
                      "RT1 latched %s s after RT2 (bound %.1f s)" % (None if latch is None else "%.2f" % (latch - t0),
                                                                     RELAY_LATENCY))
            if latch is not None:
                rep.measure("rt1_relay_latency", latch - t0, "s sim")
        end = time.monotonic() + 30.0
        t_stop = None
        while t_stop is None and time.monotonic() < end:
            t_stop = run.stop_after(rt, t0, eps=0.02, hold=1.0)
            if t_stop is None:
                run.wait_for(lambda: False, 0.2)  # polling the recorded ground truth
        stops[rt] = t_stop
        bound = v0[rt] / max_decel(run.repo, rt) + LOCAL_LATENCY
        ok = t_stop is not None and latch is not None and t_stop - latch <= bound
        if t_stop is not None and latch is not None:
            rep.measure("%s_braking_time" % rt, t_stop - latch, "s sim from its latch at %.2f m/s (bound %.2f s)" % (
                v0[rt], bound))
        rep.check("%s_stops_within_braking_time" % rt, ok, "standstill %s, latch %s, bound %.2f s" % (t_stop, latch, bound))
        st = run.last_state(rt)
        rep.check("%s_reports_emergency_stop" % rt, st is not None and st.status.startswith("emergency stop"),
                  "status %r" % (st and st.status))
    if None in stops.values():
        raise Abort()

    # ---- held; a resume while the switch is in force is refused -------------------------------
    t_held = max(stops.values())
    r = EmergencyStopResume()
    r.source = "bus_estop_test operator"
    resume_rt2.publish(r)
    refused = run.wait_for(lambda: run.rosout_matches("/rt2/navigator", "refused: the stop switch of"), 30.0)
    rep.check("resume_refused_while_switch_in_force", refused,
              "no 'refused: the stop switch ...' from /rt2/navigator after a resume with the switch at stop")
    ok = run.wait_for(lambda: run.clock and run.clock[-1][1] >= t_held + HOLD_S, 120.0)
    rep.check("clock_runs_while_stopped", ok, "sim clock did not advance %.0f s while stopped" % HOLD_S)
    for rt in run.TRACTORS:
        again = run.moving_again_after(rt, stops[rt] + 0.5, eps=0.02)
        rep.check("%s_stays_stopped" % rt, again is None, "moved again at %s s without an accepted resume" % again)
        e = latches(run, rt)[-1][1]
        rep.check("%s_still_engaged" % rt, e.engaged, "estop_state released before any accepted resume")

    # ---- the switch released: not a resume ----------------------------------------------------
    inject(run, "rt2", stop_frame(SWITCH, False, 1))
    ok = run.wait_for(lambda: latches(run, "rt2")[-1][1].bus_stop_sources == "", 30.0)
    rep.check("rt2_sees_the_switch_released", ok, "bus_stop_sources still %r" % latches(run, "rt2")[-1][1].bus_stop_sources)
    t_rel = run.sim_now()
    run.wait_for(lambda: run.clock and run.clock[-1][1] >= t_rel + 3.0, 60.0)
    for rt in run.TRACTORS:
        again = run.moving_again_after(rt, stops[rt] + 0.5, eps=0.02)
        rep.check("%s_still_stopped_after_release" % rt, again is None and latches(run, rt)[-1][1].engaged,
                  "moved at %s s or released by the switch alone" % again)

    # ---- the documented resume, on RT1: both go ---------------------------------------------
    resume_rt1.publish(r)
    t_resume = run.sim_now()
    for rt in run.TRACTORS:
        ok = run.wait_for(lambda rt=rt: not latches(run, rt)[-1][1].engaged, 30.0)
        rep.check("%s_released_by_the_resume" % rt, ok, "%s still engaged 30 s after the resume" % rt)
        ok = run.wait_for(lambda rt=rt: run.moving_again_after(rt, t_resume, eps=0.1) is not None, 60.0)
        rep.check("%s_drives_again" % rt, ok, "%s not moving after the resume" % rt)
        if ok:
            rep.measure("%s_moving_after_resume" % rt, run.moving_again_after(rt, t_resume, eps=0.1) - t_resume, "s sim")

    run.check_safe_and_covered(run.wait_done(150.0))


def main(argv):
    out_file, repo = argv[0], argv[1]
    run = PairRun(Report("bus_estop_test", out_file), repo, "busestop", wall_limit=240.0)
    run_test(run, body)


if __name__ == "__main__":
    main(sys.argv[1:])

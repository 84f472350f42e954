"""Fault test: ECU command timeout in the full two-tractor stack (launch/sim_pair.launch,
test_short_pair job, lock-step sim clock, one host). RT1's navigator is frozen with SIGSTOP 40 %
into its first pass. Asserts: the sim clock goes on without it after ~silence_timeout (5 s wall;
sim_clock says so on rosout); RT1's ECU declares the commands lost 0.3 s (+ one 0.05 s ECU cycle)
after the last valid one and brakes the tractor to a standstill within command_timeout + cycle +
v / max_decel (docs/can.md) + one 0.1 s ground-truth sample; RT2 is stopped by the cooperation
server because RT1's state is stale (docs/server.md: a stale state holds both tractors) and
comes to a standstill; both stay still while RT1 is frozen. SIGCONT: the navigator acknowledges
again and is re-admitted (a second, 2 s freeze then holds the clock: it waits for it again);
RT1 drives again and the job completes with no collision and every swath covered once.
Prints the measured stop times (MEASURED lines). Usage: ecu_freeze_test.sh <junit.xml>

Run by test/ecu_freeze_test.sh: python3 -m tractor_coop_systest.ecu_freeze <junit.xml>
"""
import os
import signal
import sys
import time

from fault_harness import Abort, PairRun, Report, run_test
from tractor_coop_systest import REPO, vehicle

out_file, repo = sys.argv[1], REPO
SILENCE_TIMEOUT = 5.0   # s wall, sim_pair.launch's sim_clock ~silence_timeout
COMMAND_TIMEOUT = 0.3   # s, ECU ~command_timeout (docs/can.md)
ECU_CYCLE = 0.05        # s, sim_tractor.launch ecu_cycle
SAMPLE = 0.1            # s, ground-truth period (GNSS epoch)
RT2 = vehicle.figures("rt2")  # the core's vehicle parameters, SI
STATE_TIMEOUT = 0.5     # s, the server's ~state_timeout (docs/server.md)
PERIOD = 0.1            # s, server cycle and navigator control period
STANDSTILL = 0.05       # m/s for RT2, stopped through its speed command (exponential speed decay)

report = Report("ecu_freeze_test", out_file)
run = PairRun(report, repo, "ecufreeze")


def body(run):
    run.start()
    run.wait_mid_pass("rt1", 0.4)
    pid = run.node_pid("/rt1/navigator")
    if not report.check("navigator_pid", pid is not None, "no pid for /rt1/navigator"):
        raise Abort()
    with run.lock:
        v_freeze = run.speed_at("rt1", len(run.truth["rt1"]) - 1)
    wall_freeze = time.monotonic()
    os.kill(pid, signal.SIGSTOP)
    report.measure("rt1_speed_at_freeze", v_freeze, "m/s")

    # The clock goes on without the silent navigator after silence_timeout wall seconds. The freeze
    # in sim time is the frozen navigator's last state (this script's own clock view lags).
    def frozen_at():
        return run.states["rt1"][-1][1].header.stamp.to_sec()
    ok = run.wait_for(lambda: run.clock[-1][1] > frozen_at() + 1.0, SILENCE_TIMEOUT + 20.0)
    with run.lock:
        sim_freeze = frozen_at()
        resumed_wall = next((w for w, s in run.clock if s > sim_freeze + 0.2), None) if ok else None
    report.measure("rt1_frozen_at", sim_freeze, "s sim")
    report.check("clock_runs_while_frozen", ok, "sim time stayed at %.2f s for %.0f s wall" %
                 (sim_freeze, SILENCE_TIMEOUT + 20.0))
    if resumed_wall is not None:
        report.measure("clock_paused_wall", resumed_wall - wall_freeze, "s")
        report.check("clock_waits_silence_timeout", resumed_wall - wall_freeze >= SILENCE_TIMEOUT - 0.5,
                     "the clock moved on %.2f s after the freeze (silence_timeout %.1f s)" %
                     (resumed_wall - wall_freeze, SILENCE_TIMEOUT))
    ok = run.wait_for(lambda: bool(run.rosout_matches("/sim_clock", r"/rt1/navigator silent", wall_freeze)), 10.0)
    report.check("sim_clock_drops_the_navigator", ok, "no 'rt1/navigator silent' from sim_clock on rosout")

    # RT1's ECU: commands lost, braking to a standstill.
    def ecu_holding():
        return any(w > wall_freeze and m.commands_lost and m.holding for w, m in run.ecu["rt1"])
    ok = run.wait_for(ecu_holding, 20.0)
    if not report.check("rt1_ecu_commands_lost", ok, "rt1 ECU never reported commands lost"):
        raise Abort()
    with run.lock:
        hold = next(m for w, m in run.ecu["rt1"] if w > wall_freeze and m.commands_lost and m.holding)
    last_cmd = hold.last_valid_command.to_sec()
    detect = hold.hold_started.to_sec() - last_cmd
    report.measure("rt1_command_loss_detected_after", detect, "s sim")
    report.check("rt1_loss_after_command_timeout", COMMAND_TIMEOUT - 1e-6 <= detect <= COMMAND_TIMEOUT + ECU_CYCLE + 1e-6,
                 "hold %.3f s after the last valid command (timeout %.2f s, cycle %.2f s)" %
                 (detect, COMMAND_TIMEOUT, ECU_CYCLE))
    ok = run.wait_for(lambda: run.clock[-1][1] > last_cmd + 30.0, 30.0)  # both tractors have time to stop
    t_stop1 = run.stop_after("rt1", last_cmd)
    ecu_stop = vehicle.ecu_stop_time("rt1", v_freeze)
    bound = COMMAND_TIMEOUT + ECU_CYCLE + ecu_stop + SAMPLE
    if report.check("rt1_stops", t_stop1 is not None, "rt1 not at a standstill after the freeze"):
        report.measure("rt1_stop_time", t_stop1 - last_cmd, "s sim after the last command")
        report.measure("rt1_stop_time_bound", bound, "s sim")
        report.check("rt1_stop_within_bound", t_stop1 - last_cmd <= bound,
                     "stopped %.2f s after the last command, bound %.2f s (0.3 + 0.05 + ECU stop %.3f s from %.3f m/s"
                     " + 0.1)" % (t_stop1 - last_cmd, bound, ecu_stop, v_freeze))
    # RT2: held by the cooperation (RT1's state stale) and at a standstill.
    with run.lock:
        held = [m.status for w, m in run.states["rt2"] if w > wall_freeze and m.stopped]
    report.check("rt2_held_rt1_state_stale", any("rt1 state" in s for s in held),
                 "rt2 statuses while rt1 frozen: %s" % sorted(set(held))[:5])
    # RT2 stops through its navigator: RT1's state is stale after state_timeout, the server's next
    # cycle commands the stop, the navigator's next tick, then RT2's dead time and speed lag from the
    # fastest it drove after the freeze.
    t_stop2 = run.stop_after("rt2", sim_freeze, eps=STANDSTILL)
    t_still2 = run.stop_after("rt2", sim_freeze)  # 0.02 m/s: the end of the exponential tail
    if report.check("rt2_stops", t_stop2 is not None, "rt2 not at a standstill while rt1 is frozen"):
        with run.lock:
            v2 = max(run.speed_at("rt2", i) for i, r in enumerate(run.truth["rt2"])
                     if i >= 2 and sim_freeze <= r[1] <= t_stop2)
        bound2 = STATE_TIMEOUT + PERIOD + PERIOD + RT2["dead_time"] + vehicle.stop_time(
            "rt2", v2, STANDSTILL) + SAMPLE
        report.measure("rt2_stop_time", t_stop2 - sim_freeze, "s sim after the freeze")
        report.measure("rt2_stop_time_bound", bound2, "s sim (peak %.3f m/s)" % v2)
        report.check("rt2_stop_within_bound", t_stop2 - sim_freeze <= bound2,
                     "rt2 stopped %.2f s after the freeze, bound %.2f s" % (t_stop2 - sim_freeze, bound2))

    # Still both standing when the navigator is woken up.
    wall_cont = time.monotonic()
    sim_cont = run.sim_now()
    for rt, t_stop in (("rt1", t_stop1), ("rt2", t_still2)):
        if t_stop is None:
            continue
        with run.lock:
            tr = [(s, x, y) for w, s, x, y, _ in run.truth[rt] if t_stop <= s]
        span = max((abs(x - tr[0][1]) + abs(y - tr[0][2]) for s, x, y in tr), default=float("nan"))
        report.check("%s_still_while_frozen" % rt, bool(tr) and span < 0.05,
                     "%s moved %.3f m after its stop while rt1 was frozen" % (rt, span))
    os.kill(pid, signal.SIGCONT)

    # Re-admitted: acknowledges again, and the clock waits for it again (a short freeze holds the clock).
    ok = run.wait_for(lambda: any(w > wall_cont for w, _ in run.acks.get("/rt1/navigator", [])), 20.0)
    report.check("navigator_acknowledges_again", ok, "no /sim/ack from /rt1/navigator after SIGCONT")
    ok = run.wait_for(lambda: run.moving_again_after("rt1", sim_cont) is not None, 60.0)
    report.check("rt1_resumes", ok, "rt1 did not drive again after SIGCONT")
    if ok:
        report.measure("rt1_resume_after", run.moving_again_after("rt1", sim_cont) - sim_cont, "s sim")
    if run.launch.poll() is None:
        # A 2 s freeze (the fault's length, not a synchronisation). The clock as this script sees it
        # lags the real one by its own subscriber delay (tens of ms wall = up to a second of sim time
        # at the free-running rate), so the advance is taken between 0.5 s and 2 s into the freeze.
        os.kill(pid, signal.SIGSTOP)
        time.sleep(0.5)
        before = run.sim_now()
        time.sleep(1.5)
        after = run.sim_now()
        os.kill(pid, signal.SIGCONT)
        report.measure("clock_advance_during_short_freeze", after - before, "s sim in 1.5 s wall")
        report.check("navigator_readmitted", after - before <= 0.05 + 1e-6,  # at most one tick
                     "the clock advanced %.2f s of sim time during 1.5 s of a 2 s freeze (< silence_timeout): "
                     "the navigator was not a participant again" % (after - before))
    run.check_safe_and_covered(run.wait_done(120.0))


run_test(run, body)

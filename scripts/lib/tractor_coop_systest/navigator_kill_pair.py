"""Fault test: a navigator killed with SIGKILL mid-pass in the full two-tractor stack
(launch/sim_pair.launch, test_short_pair job, lock-step sim clock, one host), respawned by
roslaunch (navigator_respawn:=true) and resuming from its durable progress journal
(journal_dir: <dir>/rtN.journal). RT2's navigator is killed 40 % into its first pass. Asserts:
the journal at the kill holds that segment and a position at most 1 m behind the tractor; roslaunch
starts a new process; RT2's ECU declares the commands lost and brakes RT2 to a standstill within
command_timeout + cycle + v / max_decel + one sample (docs/can.md); RT1 is held by the cooperation
server (RT2's state stale) and stands; the new navigator's first state is on the same segment and
pass; both drive again; the job completes (metrics.json) with no collision, every swath covered
exactly once (swath_coverage), and the ground truth covers the interrupted pass lane end to end and
never goes back along it by more than 0.3 m (no swath skipped, none worked twice beyond the
overlap). Prints the measured stop times. Usage: navigator_kill_pair_test.sh <junit.xml>

Run by test/navigator_kill_pair_test.sh: python3 -m tractor_coop_systest.navigator_kill_pair <junit.xml>
"""
import math
import os
import re
import signal
import sys
import time

from fault_harness import Abort, PairRun, Report, run_test
from tractor_coop_systest import REPO, vehicle

out_file, repo = sys.argv[1], REPO
COMMAND_TIMEOUT = 0.3   # s, ECU ~command_timeout (docs/can.md)
ECU_CYCLE = 0.05        # s, sim_tractor.launch ecu_cycle
SAMPLE = 0.1            # s, ground-truth period
KILLED = "rt2"
OTHER = "rt1"

report = Report("navigator_kill_pair_test", out_file)
run = PairRun(report, repo, "navkill")
journal_dir = os.path.join(run.tmp, "journal")
os.makedirs(journal_dir)
# Restarted after 8 s wall, beyond sim_clock's 5 s silence_timeout: the clock drops the dead
# navigator and sim time runs on without it, as wall time would in the field (with a quicker
# restart the clock just waits and the ECU never sees a gap in sim time).
RESPAWN_DELAY = 8.0
run.launch_args.update(navigator_respawn="true", navigator_respawn_delay=str(RESPAWN_DELAY), journal_dir=journal_dir)
journal = os.path.join(journal_dir, "%s.journal" % KILLED)
node = "/%s/navigator" % KILLED


def body(run):
    run.start()
    run.wait_mid_pass(KILLED, 0.4)
    pid = run.node_pid(node)
    if not report.check("navigator_pid", pid is not None, "no pid for %s" % node):
        raise Abort()
    with run.lock:
        m = run.states[KILLED][-1][1]
        kill_segment, kill_pass = m.segment_index, m.pass_index
        kill_along, _ = run.along_pass(KILLED, m)
        v_kill = run.speed_at(KILLED, len(run.truth[KILLED]) - 1)
    wall_kill = time.monotonic()
    sim_kill = run.sim_now()
    os.kill(pid, signal.SIGKILL)
    report.measure("%s_speed_at_kill" % KILLED, v_kill, "m/s")

    with open(journal) as f:
        text = f.read()
    j_seg = int(re.search(r"segment_index (\d+)", text).group(1))
    j_arc = float(re.search(r"arc_length (\S+)", text).group(1))
    report.check("journal_holds_the_segment", j_seg == kill_segment,
                 "journal segment %d, the navigator was on segment %d" % (j_seg, kill_segment))
    report.check("journal_position_close_behind", kill_along - 1.0 <= j_arc <= kill_along + 0.3,
                 "journal s = %.2f m, tractor at %.2f m along the pass" % (j_arc, kill_along))

    ok = run.wait_for(lambda: bool(run.rosout_matches("/sim_clock", node + " silent", wall_kill)), 15.0)
    report.check("sim_clock_drops_the_dead_navigator", ok, "no '%s silent' from sim_clock on rosout" % node)
    ok = run.wait_for(lambda: run.node_pid(node) not in (None, pid), RESPAWN_DELAY + 30.0, period=0.2)
    report.check("respawned_by_roslaunch", ok, "no new %s process within 30 s" % node)

    # The ECU of the killed navigator's tractor: commands lost, braking to a standstill.
    def ecu_holding():
        return any(w > wall_kill and m.commands_lost and m.holding for w, m in run.ecu[KILLED])
    if not report.check("%s_ecu_commands_lost" % KILLED, run.wait_for(ecu_holding, 20.0),
                        "%s ECU never reported commands lost" % KILLED):
        raise Abort()
    with run.lock:
        hold = next(m for w, m in run.ecu[KILLED] if w > wall_kill and m.commands_lost and m.holding)
    last_cmd = hold.last_valid_command.to_sec()
    report.measure("%s_command_loss_detected_after" % KILLED, hold.hold_started.to_sec() - last_cmd, "s sim")

    # The respawned navigator's first state: the same segment and pass.
    ok = run.wait_for(lambda: any(w > wall_kill + 0.5 for w, _ in run.states[KILLED]), 30.0)
    with run.lock:
        after = [m for w, m in run.states[KILLED] if w > wall_kill + 0.5]
    first = after[0] if after else None
    report.check("resumes_on_the_same_pass", first is not None and first.segment_index == kill_segment and
                 first.pass_index == kill_pass,
                 "first state after the respawn: segment %s pass %s (killed on segment %d pass %d)" %
                 (first.segment_index if first else None, first.pass_index if first else None, kill_segment,
                  kill_pass))
    # The respawned navigator stamps its states with the clock's time, not the time its timer was
    # created at (before its first /clock message: roscpp's first callback then expects ~0 s).
    with run.lock:
        before = [m.header.stamp.to_sec() for w, m in run.states[KILLED] if w <= wall_kill]
    last_before = before[-1] if before else None
    stale = [round(m.header.stamp.to_sec(), 2) for m in after
             if last_before is not None and m.header.stamp.to_sec() <= last_before]
    report.check("respawned_states_not_stamped_in_the_past", last_before is not None and after and not stale,
                 "%d state(s) of the respawned navigator stamped at or before its last state before the kill "
                 "(%s s): %s" % (len(stale), last_before, stale[:5]))
    # Commands again: the ECU's first status after the hold with valid commands.
    ok = run.wait_for(lambda: any(w > wall_kill and m.header.stamp.to_sec() > hold.hold_started.to_sec() and
                                  not m.commands_lost for w, m in run.ecu[KILLED]), 30.0)
    with run.lock:
        back = next((m.header.stamp.to_sec() for w, m in run.ecu[KILLED] if w > wall_kill and
                     m.header.stamp.to_sec() > hold.hold_started.to_sec() and not m.commands_lost), None)
    if not report.check("%s_ecu_gets_commands_again" % KILLED, back is not None, "no valid command after the hold"):
        raise Abort()
    sim_back = back
    report.measure("%s_commands_back_after" % KILLED, sim_back - last_cmd, "s sim (navigator down)")

    t_stop = run.stop_after(KILLED, last_cmd, hold=0.5)
    bound = COMMAND_TIMEOUT + ECU_CYCLE + vehicle.ecu_stop_time(KILLED, v_kill) + SAMPLE
    if report.check("%s_stops" % KILLED, t_stop is not None and t_stop <= sim_back,
                    "%s not at a standstill before the respawned navigator commands it (stop %s, back %.2f)" %
                    (KILLED, t_stop, sim_back)):
        report.measure("%s_stop_time" % KILLED, t_stop - last_cmd, "s sim after the last command")
        report.measure("%s_stop_time_bound" % KILLED, bound, "s sim")
        report.check("%s_stop_within_bound" % KILLED, t_stop - last_cmd <= bound,
                     "stopped %.2f s after the last command, bound %.2f s" % (t_stop - last_cmd, bound))
    with run.lock:
        held = [m.status for w, m in run.states[OTHER] if w > wall_kill and m.stopped]
    report.check("%s_held_%s_state_stale" % (OTHER, KILLED), any("%s state" % KILLED in s for s in held),
                 "%s statuses after the kill: %s" % (OTHER, sorted(set(held))[:5]))

    metrics = run.wait_done(120.0)
    run.check_safe_and_covered(metrics)

    # The interrupted pass in the ground truth: covered end to end, never driven back along.
    with run.lock:
        geom = next(((m.pass_start.x, m.pass_start.y, m.pass_end.x, m.pass_end.y) for w, m in run.states[KILLED]
                     if m.segment_index == kill_segment and m.turn_state == 0), None)
        truth = [(x, y) for w, s, x, y, _ in run.truth[KILLED]]
    sx, sy, ex, ey = geom
    plen = math.hypot(ex - sx, ey - sy)
    ux, uy = (ex - sx) / plen, (ey - sy) / plen
    lane = [(x - sx) * ux + (y - sy) * uy for x, y in truth
            if abs(-(x - sx) * uy + (y - sy) * ux) < 0.5 and -0.5 <= (x - sx) * ux + (y - sy) * uy <= plen + 0.5]
    report.check("killed_pass_covered", bool(lane) and min(lane) <= 0.5 and max(lane) >= plen - 0.1,
                 "ground truth along the pass spans %s..%s of %.1f m" %
                 ("%.2f" % min(lane) if lane else "-", "%.2f" % max(lane) if lane else "-", plen))
    back, peak = 0.0, -1e9
    for v in lane:
        peak = max(peak, v)
        back = max(back, peak - v)
    report.measure("killed_pass_driven_back", back, "m")
    report.check("killed_pass_not_reworked", back <= 0.3, "went %.2f m back along the pass" % back)


run_test(run, body)

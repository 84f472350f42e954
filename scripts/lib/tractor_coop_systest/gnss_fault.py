"""Fault test: GNSS degraded in the full two-tractor stack (launch/sim_pair.launch,
test_short_pair job, lock-step sim clock, one host) with the field's pose path:
gnss_receiver:=true puts the simulated receiver (tractor_coop_gnss gnss_sim: NavSatFix + Imu
around config/field/datum.yaml) and gnss_input between each ECU and its navigator.
On RT2, 30 % into its first pass, the receiver reports the RTK fix lost (status 0):
gnss/degraded is true and gnss/degraded_reason says "RTK fix lost", the navigator holds
("pose estimate stale") and RT2 comes to a standstill within pose_timeout + control period +
dead_time + v / stop_decel + one sample; RT2 stands while the fix is lost; the fix returns: the
reason clears and RT2 drives again. Then the antenna position jumps 5 m sideways and stays there:
rejected ("jumped"), RT2 stops and stands (the jump is never taken for motion); the jump goes
away: RT2 recovers. The job completes with no collision and every swath covered once.
Prints the measured stop times. Usage: gnss_fault_test.sh <junit.xml>

Run by test/gnss_fault_test.sh: python3 -m tractor_coop_systest.gnss_fault <junit.xml>
"""
import os
import sys
import time

import yaml

from fault_harness import Abort, PairRun, Report, run_test
from tractor_coop_systest import REPO, vehicle

out_file, repo = sys.argv[1], REPO
RT = "rt2"
POSE_TIMEOUT = 0.5   # s, navigator ~pose_timeout default
NAV_PERIOD = 0.1     # s, control period
SAMPLE = 0.1         # s, ground-truth period
HOLD = 15.0          # s of sim time each fault lasts once the tractor stands
with open(os.path.join(repo, "config/tractors/%s.yaml" % RT)) as f:
    cfg = yaml.safe_load(f)
DEAD_TIME = vehicle.figures(RT)["dead_time"]  # the core's vehicle parameters, SI
EPOCH = float(cfg["gnss"]["period"])
STANDSTILL = 0.05    # m/s: below the tracker's creep speed (the plant's speed decays exponentially)
STARTUP_REASONS = ("", "recovering")  # once the pose was first good
CLOCK_START = 1.0    # s, sim_clock ~start_time: its first tick


def after_first_good(reasons):
    """The reasons from the first good fix on (start-up transients before it do not hold a moving
    tractor: the navigator has not started)."""
    i = next((k for k, (_, m) in enumerate(reasons) if m.data == ""), len(reasons))
    return reasons[i:]


def lag(v):
    """s for RT2's speed to fall from v to STANDSTILL once the zero command acts (the core's plant)."""
    return vehicle.stop_time(RT, v, STANDSTILL)

report = Report("gnss_fault_test", out_file)
# Free-running (rate 0): gnss_sim and gnss_input are lock-step participants, each acknowledging an
# epoch after publishing it, so a scheduling hiccup of the loaded machine holds the clock instead of
# aging the pose (it ran at rate 5 before, and still once saw a spurious "no fix for 0.5 s" beside a build).
run = PairRun(report, repo, "gnssfault", launch_args={"gnss_receiver": "true"})


def body(run):
    from geometry_msgs.msg import Vector3
    from std_msgs.msg import Bool, Int8, String
    run.start()
    reason_topic, degraded_topic = "/%s/gnss/degraded_reason" % RT, "/%s/gnss/degraded" % RT
    run.subscribe(reason_topic, String)
    run.subscribe(degraded_topic, Bool)
    status_pub = run.publisher("/%s/gnss_sim/fix_status" % RT, Int8)
    offset_pub = run.publisher("/%s/gnss_sim/position_offset" % RT, Vector3)
    reasons = run.extra[reason_topic]
    sim_node = "/%s/gnss_sim" % RT
    flags = run.extra[degraded_topic]

    def fault(name, inject, clear, reason_part, applied_log):
        """Injects, checks the stop and the standstill, clears, checks the recovery. The fault's
        sim time is when gnss_sim logged taking it (this script's own clock lags)."""
        with run.lock:
            v = run.speed_at(RT, len(run.truth[RT]) - 1)
            n_reasons, n_flags = len(reasons), len(flags)
        wall0 = time.monotonic()
        inject()
        ok = run.wait_for(lambda: bool(run.rosout_matches(sim_node, applied_log, wall0)), 10.0)
        if not report.check("%s_applied" % name, ok, "gnss_sim did not log '%s'" % applied_log):
            raise Abort()
        t0 = run.rosout_matches(sim_node, applied_log, wall0)[0][2]
        ok = run.wait_for(lambda: any(reason_part in m.data for _, m in reasons[n_reasons:]), 20.0)
        with run.lock:
            seen = sorted(set(m.data for _, m in reasons[n_reasons:]))
        report.check("%s_reported" % name, ok, "gnss/degraded_reason after the fault: %s" % seen[:4])
        ok = run.wait_for(lambda: any(m.data for _, m in flags[n_flags:]), 10.0)
        report.check("%s_degraded_flag" % name, ok, "gnss/degraded never true after the fault")
        ok = run.wait_for(lambda: any(m.header.stamp.to_sec() > t0 and m.stopped and "pose estimate stale" in m.status
                                      for _, m in run.states[RT]), 20.0)
        report.check("%s_navigator_holds" % name, ok, "%s state never 'pose estimate stale' after the fault" % RT)
        held = run.wait_for(lambda: run.clock[-1][1] > t0 + HOLD, 60.0)
        print("fault %s at %.2f s sim, waited to %.2f s sim (%s)" % (name, t0, run.sim_now(), held), flush=True)
        t_stop = run.stop_after(RT, t0, eps=STANDSTILL)
        # The speed when the zero command takes effect: after a resume it is still rising.
        with run.lock:
            idx = [i for i, r in enumerate(run.truth[RT]) if t0 <= r[1] <= (t_stop or t0 + HOLD)]
            v = max([v] + [run.speed_at(RT, i) for i in idx if i >= 2])
        # Detected at the next epoch, pose stale after pose_timeout, held at the next control tick,
        # the zero speed command acts after the dead time, then the plant's speed lag.
        bound = EPOCH + POSE_TIMEOUT + NAV_PERIOD + DEAD_TIME + lag(v) + SAMPLE
        report.measure("%s_peak_speed_after_fault" % name, v, "m/s")
        if report.check("%s_stops" % name, t_stop is not None, "%s not at a standstill within %.0f s" % (RT, HOLD)):
            report.measure("%s_stop_time" % name, t_stop - t0, "s sim after the fault")
            report.measure("%s_stop_time_bound" % name, bound, "s sim")
            report.check("%s_stop_within_bound" % name, t_stop - t0 <= bound,
                         "stopped %.2f s after the fault, bound %.2f s (%.1f + %.1f + %.1f + %.1f + lag %.2f + %.1f)" %
                         (t_stop - t0, bound, EPOCH, POSE_TIMEOUT, NAV_PERIOD, DEAD_TIME, lag(v), SAMPLE))
            # Standing, not creeping, for the last 5 s of the fault.
            with run.lock:
                tr = [(x, y) for _, s, x, y, _ in run.truth[RT] if t0 + HOLD - 5.0 <= s <= t0 + HOLD]
            span = max((abs(x - tr[0][0]) + abs(y - tr[0][1]) for x, y in tr), default=float("nan"))
            report.check("%s_stands_while_degraded" % name, bool(tr) and span < 0.01,
                         "moved %.3f m in the last 5 s of the fault" % span)
        with run.lock:
            n_reasons, n_flags = len(reasons), len(flags)
        clear()
        t1 = run.sim_now()  # at most this script's clock lag early: the resume time reads longer
        ok = run.wait_for(lambda: any(m.data == "" for _, m in reasons[n_reasons:]) and
                          any(not m.data for _, m in flags[n_flags:]), 20.0)
        report.check("%s_fix_good_again" % name, ok,
                     "gnss/degraded_reason not cleared or gnss/degraded not false after the fault went away")
        ok = run.wait_for(lambda: run.moving_again_after(RT, t1) is not None, 30.0)
        if report.check("%s_resumes" % name, ok, "%s did not drive again" % RT):
            report.measure("%s_resume_after" % name, run.moving_again_after(RT, t1) - t1, "s sim after the fix returned")
        return ok

    with run.lock:
        seen = after_first_good(reasons)
        report.check("no_degradation_before_faults", all(m.data in STARTUP_REASONS for _, m in seen),
                     "reasons before any fault: %s" % sorted(set(m.data for _, m in seen)))
    run.wait_mid_pass(RT, 0.3)
    if not fault("rtk_lost", lambda: status_pub.publish(Int8(0)), lambda: status_pub.publish(Int8(2)),
                 "RTK fix lost", "reporting fix status 0"):
        raise Abort()
    t_resumed = run.sim_now()
    # Driving again for a few seconds before the jump.
    run.wait_for(lambda: run.clock[-1][1] > t_resumed + 5.0 and run.speed_at(RT, len(run.truth[RT]) - 1) > 0.3, 30.0)
    fault("jump_5m", lambda: offset_pub.publish(Vector3(0.0, 5.0, 0.0)), lambda: offset_pub.publish(Vector3(0, 0, 0)),
          "jumped", r"offset \[0.00 5.00 0.00\]")
    run.check_safe_and_covered(run.wait_done(150.0))
    # The ECU's first cycle was stamped with its timer's stale expected time (0.05 s, before the
    # clock's first tick); it carries cycleTime now.
    with run.lock:
        first = {rt: min((r[1] for r in run.truth[rt]), default=None) for rt in run.TRACTORS}
    if all(v is not None for v in first.values()):
        report.measure("first_ground_truth_stamp", min(first.values()), "s sim")
    report.check("ecu_stamps_on_the_clock", all(v is not None and v >= CLOCK_START - 1e-6 for v in first.values()),
                 "first ground-truth stamps %s, the clock starts at %.1f s" % (first, CLOCK_START))
    with run.lock:
        unexpected = sorted(set(m.data for _, m in after_first_good(reasons) if m.data not in STARTUP_REASONS and
                                "RTK fix lost" not in m.data and "jumped" not in m.data))
    report.check("no_other_degradation", not unexpected, "other reasons seen: %s" % unexpected[:4])


run_test(run, body)

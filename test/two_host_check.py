#!/usr/bin/python3
"""Checking side of two_host_test.sh.

`agent rt1|rt2 FILE`: a rospy node inside one tractor's namespace (its own roscore). It plays that
tractor's navigator (publishes a TractorState at 10 Hz whose pose.x counts up) and, on RT2, the
cooperation server (a CoopCommand for RT1 at 10 Hz); it appends what it receives (commands, the
peer's state, link_state, diagnostics) as JSON lines with CLOCK_MONOTONIC times, which are the same
in every network namespace.

`check ...`: runs outside the namespaces, reads both agents' files, polls with timeouts, takes the
veth down and up, replays an LCM log, and writes JUnit XML.
"""
import argparse
import os
import signal
import struct
import subprocess
import sys
import time

from check_util import EventLog, Events, agent_or_check, finish_report, run_case, wait_for
from fault_harness import Report


# ---------------------------------------------------------------- agent (inside a namespace)
def agent(side, path):
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import String
    from tractor_coop_msgs.msg import CoopCommand, TractorState

    rospy.init_node("two_host_agent_" + side, disable_signals=False)
    log = EventLog(path)
    ns = "/" + side
    own_cmd = ns + "/coop/command"                     # this tractor's navigator command
    peer_state = ns + ("/peer/state" if side == "rt1" else "/rt1/state")
    rospy.Subscriber(own_cmd, CoopCommand,
                     lambda m: log("cmd", stop=m.stop, reason=m.reason, speed_setpoint=m.speed_setpoint), queue_size=100)
    rospy.Subscriber(peer_state, TractorState, lambda m: log("peer_state", x=m.pose.x, id=m.tractor_id), queue_size=100)
    rospy.Subscriber(ns + "/link_state", String, lambda m: log("link_state", state=m.data), queue_size=100)

    def diag(m):
        for s in m.status:
            log("diag", values={kv.key: kv.value for kv in s.values})
    rospy.Subscriber(ns + "/diagnostics", DiagnosticArray, diag, queue_size=100)

    state_pub = rospy.Publisher(ns + "/state", TractorState, queue_size=10)
    cmd_pub = rospy.Publisher(ns + "/rt1/coop/command", CoopCommand, queue_size=10) if side == "rt2" else None
    base = 0.0 if side == "rt1" else 1000.0
    count = [0]

    def tick(_):
        count[0] += 1
        s = TractorState()
        s.header.stamp = rospy.Time.now()
        s.header.frame_id = "map"
        s.tractor_id = side
        s.pose.x = base + count[0]
        s.pass_index = 0
        state_pub.publish(s)
        if cmd_pub is not None:
            c = CoopCommand()
            c.header.stamp = rospy.Time.now()
            c.tractor_id = "rt1"
            c.stop = False
            c.speed_setpoint = 0.75
            c.speed_limit = float("inf")
            cmd_pub.publish(c)
    rospy.Timer(rospy.Duration(0.1), tick)
    log("agent_up")
    rospy.spin()


# ---------------------------------------------------------------- checker (outside)
def read_lcm_log(path):
    """Counts events per channel of an LCM log file (format: sync 0xEDA1DA01, u64 event number,
    i64 timestamp, u32 channel length, u32 data length, channel, data)."""
    counts = {}
    with open(path, "rb") as f:
        data = f.read()
    i = 0
    while i + 28 <= len(data):
        sync, _num, _ts, clen, dlen = struct.unpack(">IqqII", data[i:i + 28])
        if sync != 0xEDA1DA01:
            raise AssertionError("bad sync word at byte %d of %s" % (i, path))
        ch = data[i + 28:i + 28 + clen].decode()
        counts[ch] = counts.get(ch, 0) + 1
        i += 28 + clen + dlen
    return counts


def check(a):
    ev1 = Events(os.path.join(a.dir, "events_rt1.jsonl"))
    ev2 = Events(os.path.join(a.dir, "events_rt2.jsonl"))
    report = Report("two_host_test", a.out)
    figures = {}

    def case(name, fn):
        return run_case(report, name, fn)

    def state_of(ev):
        e = ev.last("link_state")
        return e["state"] if e else None

    def diag_of(ev):
        e = ev.last("diag")
        return e["values"] if e else {}

    def pairing():
        wait_for(lambda: state_of(ev1) == "healthy" and state_of(ev2) == "healthy", 30.0, "both links healthy")

    def flow():
        # RT1's state reaches RT2's graph exactly (pose.x counts 1, 2, 3, ...), and RT2's reaches RT1's.
        e = wait_for(lambda: ev2.first(lambda e: e["kind"] == "peer_state" and e["id"] == "rt1"), 5.0, "RT1 state at RT2")
        assert float(e["x"]).is_integer() and 0 < e["x"] < 1000, e
        e = wait_for(lambda: ev1.first(lambda e: e["kind"] == "peer_state" and e["id"] == "rt2"), 5.0, "RT2 state at RT1")
        assert float(e["x"]).is_integer() and e["x"] > 1000, e
        # RT2's command for RT1 reaches RT1's navigator topic once the link is healthy.
        e = wait_for(lambda: ev1.last("cmd", lambda e: not e["stop"]), 5.0, "RT1 released by RT2's command")
        assert abs(e["speed_setpoint"] - 0.75) < 1e-12, e
        wait_for(lambda: len([e for e in ev2.refresh() if e["kind"] == "peer_state"]) > 10, 5.0, "10 RT1 states at RT2")
        d = wait_for(lambda: diag_of(ev1).get("rtt_samples", "0") != "0" and diag_of(ev1), 5.0, "RTT samples")
        figures["rtt_mean_ms_rt1"] = 1e3 * float(d["rtt_mean_s"])
        figures["rtt_max_ms_rt1"] = 1e3 * float(d["rtt_max_s"])
        d2 = diag_of(ev2)
        figures["rtt_mean_ms_rt2"] = 1e3 * float(d2.get("rtt_mean_s", "nan"))

    def outage():
        t_down = time.monotonic()
        subprocess.check_call(["ip", "-n", a.ns1, "link", "set", a.veth1, "down"])
        for name, ev in (("rt1", ev1), ("rt2", ev2)):
            lost = wait_for(lambda: ev.first(lambda e: e["kind"] == "link_state" and e["state"] == "lost", t_down),
                            5.0, name + " reports link lost")
            stop = wait_for(lambda: ev.first(lambda e: e["kind"] == "cmd" and e["stop"] and e["reason"] == "link lost",
                                             t_down), 5.0, name + " commanded to stop for link lost")
            figures[name + "_lost_after_s"] = lost["t"] - t_down
            figures[name + "_stop_after_s"] = stop["t"] - t_down
            # The watchdog fires timeout_s after the last heartbeat heard (sent <= one period before the
            # cut); allow scheduling slack on the loaded 2-core machine.
            assert stop["t"] - t_down <= a.watchdog + 0.3, "%s stopped %.3f s after the cut" % (name, stop["t"] - t_down)
        # Nothing crosses while it is down.
        time.sleep(0.3)  # not synchronisation: a window in which nothing may arrive
        t_quiet = time.monotonic()
        time.sleep(0.5)
        assert ev2.first(lambda e: e["kind"] == "peer_state", t_quiet) is None, "RT1 state crossed a down link"

    def recovery():
        t_up = time.monotonic()
        subprocess.check_call(["ip", "-n", a.ns1, "link", "set", a.veth1, "up"])
        for ns, dev in ((a.ns1, a.veth1), (a.ns2, a.veth2)):  # link down drops the route with it
            subprocess.check_call(["ip", "-n", ns, "route", "replace", "224.0.0.0/4", "dev", dev])
        for name, ev in (("rt1", ev1), ("rt2", ev2)):
            healthy = wait_for(lambda: ev.first(lambda e: e["kind"] == "link_state" and e["state"] == "healthy", t_up),
                               10.0, name + " healthy again")
            rec = ev.first(lambda e: e["kind"] == "link_state" and e["state"] == "recovering", t_up)
            figures[name + "_resumed_after_s"] = healthy["t"] - t_up
            if rec is not None:
                figures[name + "_recovering_for_s"] = healthy["t"] - rec["t"]
                assert healthy["t"] - rec["t"] >= a.resume - 0.05, "%s resumed after %.3f s of health" % (
                    name, healthy["t"] - rec["t"])
            assert healthy["t"] - t_up >= a.resume - 0.05, "%s resumed %.3f s after the link came back" % (
                name, healthy["t"] - t_up)
        e = wait_for(lambda: ev1.first(lambda e: e["kind"] == "cmd" and not e["stop"], t_up), 5.0, "RT1 released")
        wait_for(lambda: ev2.first(lambda e: e["kind"] == "cmd" and not e["stop"], t_up), 5.0, "RT2 released")
        wait_for(lambda: ev2.first(lambda e: e["kind"] == "peer_state", e["t"]), 5.0, "RT1 state flowing again")

    def replay():
        # The recording: rt2's recorder (link_recorder: LCM log format, hardened receive path) heard
        # both sides' channels.
        os.kill(a.logger_pid, signal.SIGINT)
        wait_for(lambda: not os.path.exists("/proc/%d" % a.logger_pid) or
                 open("/proc/%d/stat" % a.logger_pid).read().split()[2] == "Z", 5.0, "link_recorder exits")
        log = os.path.join(a.dir, "link.lcmlog")
        counts = read_lcm_log(log)
        figures["recorded"] = counts
        for ch in ("TRACTOR_COOP/rt1/STATE", "TRACTOR_COOP/rt1/HEARTBEAT", "TRACTOR_COOP/rt2/HEARTBEAT",
                   "TRACTOR_COOP/rt2/COMMAND", "TRACTOR_COOP/rt2/STATE"):
            assert counts.get(ch, 0) > 5, "%s: %d recorded" % (ch, counts.get(ch, 0))
        before1, before2 = diag_of(ev1), diag_of(ev2)
        # A plain recorder (no key) in RT1's namespace records what the player sends.
        plain = os.path.join(a.dir, "replayed.lcmlog")
        sub = subprocess.Popen(["ip", "netns", "exec", a.ns1, a.recorder, a.url, plain],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_for(lambda: os.path.exists(plain), 5.0, "plain subscriber started")
            subprocess.check_call(["ip", "netns", "exec", a.ns1, "lcm-logplayer", "--lcm-url=" + a.url, "-s", "4", log],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)
            t_end = time.monotonic()

            def dropped(d):
                return int(d.get("dropped_replayed", 0)) + int(d.get("dropped_unproven_boot", 0))
            wait_for(lambda: ev1.first(lambda e: e["kind"] == "diag", t_end) and ev2.first(lambda e: e["kind"] == "diag", t_end),
                     5.0, "diagnostics after the replay")
            after1, after2 = diag_of(ev1), diag_of(ev2)
        finally:
            sub.send_signal(signal.SIGINT)
            sub.wait(10)
        seen = read_lcm_log(plain)
        figures["plain_subscriber_saw"] = sum(seen.values())
        figures["rejected_as_replay_rt1"] = dropped(after1) - dropped(before1)
        figures["rejected_as_replay_rt2"] = dropped(after2) - dropped(before2)
        assert seen.get("TRACTOR_COOP/rt2/STATE", 0) > 5 and seen.get("TRACTOR_COOP/rt1/STATE", 0) > 5, seen
        # The player re-sends rt2's packets into RT1's link and rt1's into RT2's link: all refused.
        assert dropped(after1) - dropped(before1) >= counts["TRACTOR_COOP/rt2/HEARTBEAT"] // 2, (before1, after1)
        assert dropped(after2) - dropped(before2) >= counts["TRACTOR_COOP/rt1/HEARTBEAT"] // 2, (before2, after2)
        # and the live link neither accepted them nor broke.
        assert int(after1["accepted_state"]) - int(before1["accepted_state"]) < 100, (before1, after1)
        assert state_of(ev1) == "healthy" and state_of(ev2) == "healthy"

    def rogue():
        # A second RT1 on RT1's computer with a key of its own: everything it sends reaches RT2 and
        # is dropped there as bad_tag; the real link stays healthy and RT1 stays released.
        key = os.path.join(a.dir, "rogue.key")
        subprocess.check_call([a.keygen, key], stdout=subprocess.DEVNULL)
        before = int(diag_of(ev2).get("dropped_bad_tag", 0))
        t0 = time.monotonic()
        env = dict(os.environ, ROS_MASTER_URI="http://%s:11311" % a.ip1, ROS_IP=a.ip1, ROS_HOSTNAME=a.ip1)
        p = subprocess.Popen(["ip", "netns", "exec", a.ns1, a.client, "__ns:=/rogue", "_key_file:=" + key,
                              "_lcm_url:=" + a.url], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_for(lambda: int(diag_of(ev2).get("dropped_bad_tag", 0)) - before >= 10, 10.0, "RT2 drops the rogue as bad_tag")
        finally:
            p.terminate()
            p.wait(10)
        figures["rogue_bad_tag_dropped_rt2"] = int(diag_of(ev2).get("dropped_bad_tag", 0)) - before
        assert ev2.first(lambda e: e["kind"] == "link_state" and e["state"] != "healthy", t0) is None, "RT2's link broke"
        assert ev1.first(lambda e: e["kind"] == "cmd" and e["stop"], t0) is None, "RT1 was stopped"
        assert ev2.first(lambda e: e["kind"] == "cmd" and e["stop"], t0) is None, "RT2 was stopped"

    ok = case("pairing", pairing)
    ok = ok and case("state_and_commands_flow_both_ways", flow)
    ok = ok and case("veth_down_both_stop_within_watchdog", outage)
    ok = ok and case("veth_up_both_resume_after_resume_time", recovery)
    ok = ok and case("link_recording_replayed_is_rejected", replay)
    ok and case("rogue_sender_with_wrong_key_is_rejected", rogue)
    return finish_report(report, figures, 6)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--dir", required=True)
    p.add_argument("--ns1", required=True)
    p.add_argument("--ns2", required=True)
    p.add_argument("--veth1", required=True)
    p.add_argument("--veth2", required=True)
    p.add_argument("--url", required=True)
    p.add_argument("--logger-pid", type=int, required=True)
    p.add_argument("--watchdog", type=float, required=True)
    p.add_argument("--resume", type=float, required=True)
    p.add_argument("--ip1", required=True)
    p.add_argument("--client", required=True)
    p.add_argument("--keygen", required=True)
    p.add_argument("--recorder", required=True)
    return agent_or_check(agent, check, p)


if __name__ == "__main__":
    sys.exit(main())

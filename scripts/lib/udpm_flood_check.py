"""System test of the link's receive path under a datagram flood (test/udpm_flood_test.sh).

Runs the short pair job (launch/sim_pair.launch, test_short_pair.yaml, fault_harness.PairRun) on
a free LCM port. While both tractors work, a hostile host on the multicast group first sends the
LC03 datagram that crashes liblcm's udpm receive path (fragment 0, offset 0xFFFFFFF0, msg_size
1024, 32 bytes) to each of the six link channels, then rounds of random and mutated datagrams (built
from genuine datagrams captured off the group) at full rate to every channel, for at least
FLOOD_MIN_WALL seconds. Asserts: link_client and the server keep their process (same pid, alive),
the link stays healthy at both ends, the heartbeat age stays below half the watchdog time in every
link diagnostics sample during the flood (heartbeat_age_max_s: the worst gap of the second before
each sample), both ends counted the crash datagrams as bad_fragment, and the job completes with no
collision and every swath covered once.

    udpm_flood_check.py <junit.xml> <repo>
    udpm_flood_check.py flood <lcm port> <seconds>     (the attacker process it starts)
"""
import json
import os
import random
import socket
import struct
import subprocess
import sys
import time

from fault_harness import Abort, PairRun, Report, free_port, run_test

GROUP = "239.255.76.67"
WATCHDOG_TIMEOUT = 0.5        # s, config/link.yaml watchdog.timeout_s (the nodes' default)
PER_CHANNEL_PER_ROUND = 10000  # random + mutated datagrams to each channel in one round
FLOOD_MIN_WALL = 6.0          # s: several 1 Hz diagnostics samples of each end fall inside the flood
RATE = 4                      # real-time factor cap: the 204 s job lasts ~50 s wall, the flood ends mid-job
CHANNELS = ["TRACTOR_COOP/%s/%s" % (rt, kind) for rt in ("rt1", "rt2") for kind in ("STATE", "COMMAND", "HEARTBEAT")]
LINK_NODES = {"/rt1/link_client": "rt1 -> rt2", "/rt2/tractor_coop_server": "rt2 -> rt1"}
LC02, LC03 = 0x4C433032, 0x4C433033


def crash_datagram(channel):
    """LC03 fragment 0 of 1 with fragment_offset 0xFFFFFFF0, msg_size 1024 and 32 payload bytes."""
    return struct.pack(">IIIIHH", LC03, 1, 1024, 0xFFFFFFF0, 0, 1) + channel.encode() + b"\0" + b"A" * 32


def random_datagram(rng, channel):
    """A datagram aimed at `channel`: an LC02 header and the channel with random payload, an LC03
    fragment carrying the channel with random fields, or random bytes behind a random magic."""
    kind = rng.randrange(4)
    body = rng.randbytes(rng.randrange(0, 1500))
    if kind <= 1:
        return struct.pack(">II", LC02, rng.getrandbits(32)) + channel.encode() + b"\0" + body
    if kind == 2:
        no = rng.randrange(3)
        head = struct.pack(">IIIIHH", LC03, rng.getrandbits(32), rng.choice((0, 1, 1024, 0xFFFFFFFF, rng.getrandbits(32))),
                           rng.choice((0, 0xFFFFFFF0, rng.getrandbits(32))), no, rng.randrange(4))
        return head + (channel.encode() + b"\0" if no == 0 else b"") + body[:1400]
    return struct.pack(">I", rng.getrandbits(32)) + body


def mutate(rng, d):
    """1 to 3 edits of a genuine datagram: bit flips, byte values (0 included), cuts, appended
    bytes, insertions, deletions, a header word set to an edge value."""
    d = bytearray(d)
    edges = (0, 1, 0xFFFFFFFF, 0xFFFFFFF0, 63, 64, 1400, 1401, LC02, LC03)
    for _ in range(rng.randrange(1, 4)):
        at = rng.randrange(len(d)) if d else 0
        op = rng.randrange(7)
        if op == 0 and d:
            d[at] ^= 1 << rng.randrange(8)
        elif op == 1 and d:
            d[at] = rng.choice((0, 0xFF, rng.randrange(256)))
        elif op == 2:
            del d[rng.randrange(len(d) + 1):]
        elif op == 3:
            d += rng.randbytes(rng.randrange(1, 200))
        elif op == 4:
            d.insert(at, rng.randrange(256))
        elif op == 5 and d:
            del d[at]
        elif op == 6 and len(d) >= 20:
            w = 4 * rng.randrange(5)
            d[w:w + 4] = struct.pack(">I", rng.choice(edges))
    return bytes(d)


def capture(port, want=60, timeout=10.0):
    """Genuine datagrams of the running link, read off the group with a plain socket."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind((GROUP, port))
    s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, socket.inet_aton(GROUP) + socket.inet_aton("0.0.0.0"))
    s.settimeout(0.5)
    got, end = [], time.monotonic() + timeout
    try:
        while len(got) < want and time.monotonic() < end:
            try:
                got.append(s.recv(2048))
            except socket.timeout:
                pass
    finally:
        s.close()
    return got


def flood_sender():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    return s


def link_diagnostics(run, since):
    """Link diagnostics of each link node received after `since` (wall): {node: [(wall, values)]}."""
    out = {n: [] for n in LINK_NODES}
    with run.lock:
        for w, m in run.extra.get("/diagnostics", []):
            if w < since:
                continue
            for st in m.status:
                for node in LINK_NODES:
                    if st.name.startswith(node + ": link"):
                        out[node].append((w, {kv.key: kv.value for kv in st.values}))
    return out


def body(run, lcm_port):
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import String
    report = run.report
    run.start()
    run.subscribe("/diagnostics", DiagnosticArray)
    for ns in ("rt1", "rt2"):
        run.subscribe("/%s/link_state" % ns, String)  # latched: the current state arrives at once
    run.wait_mid_pass("rt1", 0.2)
    pids = {n: run.node_pid(n) for n in LINK_NODES}
    if not report.check("link_node_pids", all(pids.values()), "pids %r" % pids):
        raise Abort()
    healthy = run.wait_for(lambda: all(
        run.extra.get("/%s/link_state" % ns) and run.extra["/%s/link_state" % ns][-1][1].data == "healthy"
        for ns in ("rt1", "rt2")), 30.0)
    if not report.check("link_healthy_before", healthy, "the link is not healthy at both ends before the flood"):
        raise Abort()
    # The attacker is its own process (no rospy threads to share the interpreter with): full rate.
    proc = subprocess.run([sys.executable, os.path.abspath(__file__), "flood", str(lcm_port), str(FLOOD_MIN_WALL)],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    if not report.check("flood_sent", proc.returncode == 0, "flooder failed: %s" % proc.stderr[-500:]):
        raise Abort()
    f = json.loads(proc.stdout)
    t0, t1 = f["t0"], f["t1"]
    for node in LINK_NODES:
        pid = pids[node]
        alive = run.launch.poll() is None and run.node_pid(node) == pid and os.path.exists("/proc/%d" % pid)
        report.check("%s_alive" % node.strip("/").replace("/", "_"), alive,
                     "%s (pid %d) is gone right after the flood" % (node, pid))
    report.check("genuine_datagrams_captured", f["captured"] >= 20, "%d captured" % f["captured"])
    report.measure("flood_datagrams_sent", f["sent"], "datagrams")
    report.measure("flood_rate", f["sent"] / (t1 - t0), "datagrams/s")
    report.measure("flood_wall", t1 - t0, "s")

    # One more diagnostics sample from each end after the flood, then the checks.
    run.wait_for(lambda: all(any(w > t1 for w, _ in v) for v in link_diagnostics(run, t1).values()), 5.0)
    diags = link_diagnostics(run, t0)
    for node in LINK_NODES:
        samples = [v for w, v in diags[node] if w <= t1 + 1.0]
        ages = [float(v.get("heartbeat_age_max_s", "nan")) for v in samples]
        report.check("%s_diagnostics_during_flood" % node.strip("/").replace("/", "_"), len(samples) >= 3,
                     "%d link diagnostics samples during the flood" % len(samples))
        worst = max(ages) if ages else float("nan")
        report.measure("%s_heartbeat_age_max" % node.strip("/").replace("/", "_"), worst, "s")
        report.check("%s_heartbeat_age_below_half_watchdog" % node.strip("/").replace("/", "_"),
                     bool(ages) and worst < WATCHDOG_TIMEOUT / 2,
                     "heartbeat age up to %.3f s during the flood (limit %.3f s); samples %r" %
                     (worst, WATCHDOG_TIMEOUT / 2, ages))
        last = diags[node][-1][1] if diags[node] else {}
        bad_fragment = int(last.get("udpm_dropped_bad_fragment", 0))
        report.measure("%s_udpm_dropped_total" % node.strip("/").replace("/", "_"), int(last.get("udpm_dropped_total", 0)),
                       "datagrams")
        report.check("%s_counted_crash_datagrams" % node.strip("/").replace("/", "_"), bad_fragment >= len(CHANNELS),
                     "udpm_dropped_bad_fragment %d (the crash datagram went to %d channels)" %
                     (bad_fragment, len(CHANNELS)))
    with run.lock:
        not_healthy = [(ns, m.data) for ns in ("rt1", "rt2") for w, m in run.extra.get("/%s/link_state" % ns, [])
                       if w >= t0 and m.data != "healthy"]
    report.check("link_stays_healthy", not not_healthy, "link states during/after the flood: %r" % not_healthy)
    run.check_safe_and_covered(run.wait_done(150.0))


def flood(port, min_wall, seed=14):
    """The attacker: captures genuine datagrams, sends the crash datagram to every channel, then
    PER_CHANNEL_PER_ROUND random and mutated datagrams per channel per round (made before the
    round, so the round goes at the socket's rate) until min_wall seconds passed. Prints JSON."""
    genuine = capture(port)
    if not genuine:
        sys.exit("no genuine datagram on port %d" % port)
    rng = random.Random(seed)
    pool = [random_datagram(rng, ch) if i % 2 == 0 else mutate(rng, rng.choice(genuine))
            for ch in CHANNELS for i in range(PER_CHANNEL_PER_ROUND)]
    tx = flood_sender()
    dest = (GROUP, port)
    t0 = time.monotonic()
    for ch in CHANNELS:
        tx.sendto(crash_datagram(ch), dest)
    sent, rounds = len(CHANNELS), 0
    while rounds == 0 or time.monotonic() - t0 < min_wall:
        if rounds > 0:  # later rounds: fresh mutations and random datagrams
            pool = [random_datagram(rng, ch) if i % 2 == 0 else mutate(rng, rng.choice(genuine))
                    for ch in CHANNELS for i in range(PER_CHANNEL_PER_ROUND)]
        for d in pool:
            try:
                tx.sendto(d, dest)
                sent += 1
            except OSError:  # a mutation grown past what one datagram carries is not sent
                pass
        rounds += 1
    print(json.dumps({"t0": t0, "t1": time.monotonic(), "sent": sent, "rounds": rounds, "captured": len(genuine)}))


def main(out_file, repo):
    report = Report("udpm_flood_test", out_file)
    lcm_port = free_port(socket.SOCK_DGRAM)
    run = PairRun(report, repo, "udpmflood",
                  launch_args={"lcm_url": "udpm://%s:%d?ttl=0" % (GROUP, lcm_port)}, rate=RATE, wall_limit=240.0)
    run_test(run, lambda r: body(r, lcm_port))


if __name__ == "__main__":
    if sys.argv[1] == "flood":
        flood(int(sys.argv[2]), float(sys.argv[3]))
    else:
        main(sys.argv[1], sys.argv[2])

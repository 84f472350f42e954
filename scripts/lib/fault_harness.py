"""Shared harness of the fault system tests (test/*_test.sh; docs/faults.md).

Runs the full two-tractor stack on one host (launch/sim_pair.launch on its own roscore, a free
master port, unique CAN bus names, LCM port and out dir, no bag), records what the tests need
(ground truth, navigator states, ECU status, clock, lock-step acknowledgements, rosout), lets the
test inject faults (signals to a node's process, messages to a node), waits for the end of the
job, reads the recorder's metrics.json and writes the JUnit XML every *_test.sh writes.

    from fault_harness import Report, PairRun
    report = Report("my_fault_test", junit_path)
    run = PairRun(report, repo, "myfault", launch_args={"gnss_receiver": "true"})
    def body(run):
        run.start()
        ...  run.report.check(name, ok, why); run.report.measure(name, value, unit)
    run_test(run, body)   # then stops everything, writes the JUnit file, exits 0 / 1

Polling (wait_for) is synchronisation with a timeout; fixed sleeps are never used for it.
"""
import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
import xml.sax.saxutils as su
import xmlrpc.client


class Report:
    """Test cases and measurements of one test script, written as JUnit XML (one testsuite)."""

    def __init__(self, suite, out_file):
        self.suite = suite
        self.out_file = os.path.realpath(out_file)
        self.cases = []          # (name, failure text or None, seconds)
        self.measurements = []   # (name, value, unit)
        self._t = time.monotonic()

    def check(self, name, ok, why):
        """Records one test case: passed when ok, else failed with `why`. Returns ok."""
        now = time.monotonic()
        self.cases.append((name, None if ok else why, now - self._t))
        self._t = now
        print("%-44s %s" % (name, "ok" if ok else "FAILED: " + why), flush=True)
        return bool(ok)

    def measure(self, name, value, unit):
        """A measured figure (printed now, and as a property of the suite)."""
        self.measurements.append((name, value, unit))
        print("MEASURED %s = %s %s" % (name, "%.3f" % value if isinstance(value, float) else value, unit), flush=True)

    def failures(self):
        return sum(1 for _, f, _ in self.cases if f is not None)

    def write(self):
        """Writes the JUnit file; at least one case (a run that recorded nothing is a failure)."""
        if not self.cases:
            self.check("ran", False, "no test case was recorded")
        d = os.path.dirname(self.out_file)
        if d:
            os.makedirs(d, exist_ok=True)
        with open(self.out_file, "w") as f:
            f.write('<?xml version="1.0" encoding="utf-8"?>\n<testsuite name=%s tests="%d" failures="%d" errors="0" '
                    'skipped="0">\n' % (su.quoteattr(self.suite), len(self.cases), self.failures()))
            if self.measurements:
                f.write('  <properties>\n')
                for name, value, unit in self.measurements:
                    f.write('    <property name=%s value=%s/>\n' % (su.quoteattr(name), su.quoteattr(
                        ("%.3f" % value if isinstance(value, float) else str(value)) + " " + unit)))
                f.write('  </properties>\n')
            for name, failure, secs in self.cases:
                f.write('  <testcase classname=%s name=%s time="%.3f">' % (su.quoteattr(self.suite), su.quoteattr(name),
                                                                           secs))
                if failure is not None:
                    f.write('<failure message=%s>%s</failure>' % (su.quoteattr(failure[:200]), su.escape(failure)))
                f.write('</testcase>\n')
            f.write('</testsuite>\n')


def free_port(kind=socket.SOCK_STREAM):
    """A port nobody is bound to right now (TCP for the master, UDP for LCM)."""
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def tool(pkg, exe):
    """Path of a package's executable (Debian's ROS has no rosrun), "" when not built."""
    p = subprocess.run(["catkin_find", "--first-only", "--libexec", pkg, exe], stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL, text=True)
    return p.stdout.strip().splitlines()[0] if p.stdout.strip() else ""


class Abort(Exception):
    """A check the rest of the test depends on failed: finish() writes what there is."""


class PairRun:
    """One run of launch/sim_pair.launch with recording and fault injection; see the module doc."""

    TRACTORS = ("rt1", "rt2")

    def __init__(self, report, repo, name, scenario="config/scenarios/test_short_pair.yaml", launch_args=None,
                 rate=0, wall_limit=170.0):
        self.report = report
        self.repo = os.path.realpath(repo)
        self.name = name
        self.scenario = os.path.join(self.repo, scenario)
        self.tmp = tempfile.mkdtemp(prefix="tcoop_%s." % name)
        self.out = os.path.join(self.tmp, "out")
        self.launch_args = dict(launch_args or {})
        self.rate = rate
        self.procs = []
        self.launch = None
        self.lock = threading.RLock()  # re-entrant: helpers lock, and wait_for conditions call them
        self.truth = {rt: [] for rt in self.TRACTORS}    # (wall, sim, x, y, yaw)
        self.states = {rt: [] for rt in self.TRACTORS}   # (wall, TractorState)
        self.ecu = {rt: [] for rt in self.TRACTORS}      # (wall, EcuStatus)
        self.clock = []                                  # (wall, sim)
        self.acks = {}                                   # node -> [(wall, stamp)]
        self.rosout = []                                 # (wall, node, text, sim stamp)
        self.extra = {}                                  # topic -> [(wall, msg)] (subscribe())
        self._rospy = None
        self._finishing = threading.Lock()
        self._finisher = None  # the thread that took _finishing
        # A hung test still ends (a failed case, every process stopped) and SIGTERM/SIGINT stop the stack.
        self._guard = threading.Timer(wall_limit, self._wall_limit_hit, args=(wall_limit,))
        self._guard.daemon = True
        self._guard.start()
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, lambda *_: self._abort("terminated by a signal"))

    def _wall_limit_hit(self, limit):
        self._abort("test exceeded its wall time limit of %.0f s" % limit)

    def _abort(self, why):
        self.report.check("harness_abort", False, why)
        self.finish()

    # --- start and stop -------------------------------------------------------------------------

    def start(self, timeout=90.0):
        """roscore on a free port, then the launch; returns when both tractors report a state."""
        port = free_port()
        lcm_port = free_port(socket.SOCK_DGRAM)
        os.makedirs(self.out, exist_ok=True)
        os.environ.update(ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOSTNAME="127.0.0.1",
                          ROS_HOME=os.path.join(self.tmp, "home"), ROS_LOG_DIR=os.path.join(self.tmp, "log"))
        core_log = open(os.path.join(self.tmp, "roscore.log"), "w")
        self.procs.append(subprocess.Popen(["roscore", "-p", str(port)], stdout=core_log, stderr=subprocess.STDOUT,
                                           start_new_session=True))
        deadline = time.monotonic() + 60.0  # a loaded machine (load 20) took over 30 s
        while subprocess.run(["rosparam", "list"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode:
            if time.monotonic() > deadline or self.procs[-1].poll() is not None:
                self.report.check("setup", False, "roscore on port %d did not come up (%s)" % (port, core_log.name))
                raise Abort()
            time.sleep(0.2)  # polling the master's start
        args = {"scenario": self.scenario, "out": self.out, "run_id": "%s_%d" % (self.name, os.getpid()),
                "lcm_url": "udpm://239.255.76.67:%d?ttl=0" % lcm_port, "record_bag": "false", "record_lcm": "false",
                "rate": str(self.rate)}
        args.update(self.launch_args)
        self.launch_log = os.path.join(self.tmp, "roslaunch.log")
        cmd = ["roslaunch", "-p", str(port), os.path.join(self.repo, "launch", "sim_pair.launch")]
        cmd += ["%s:=%s" % kv for kv in args.items()]
        self.launch = subprocess.Popen(cmd, stdout=open(self.launch_log, "w"), stderr=subprocess.STDOUT,
                                       start_new_session=True)
        self.procs.append(self.launch)
        self.wall_start = time.monotonic()
        self._subscribe()
        ok = self.wait_for(lambda: all(self.states[rt] for rt in self.TRACTORS), timeout)
        if not self.report.check("stack_starts", ok, "no state from both navigators within %.0f s (%s)" %
                                 (timeout, self.launch_log)):
            raise Abort()
        self.report.measure("startup_wall", time.monotonic() - self.wall_start, "s")

    def _subscribe(self):
        import rospy  # after ROS_MASTER_URI is set
        from geometry_msgs.msg import PoseStamped
        from rosgraph_msgs.msg import Clock, Log
        from tractor_coop_msgs.msg import EcuStatus, SimAck, TractorState
        self._rospy = rospy
        rospy.init_node("fault_check_%s" % self.name, anonymous=True, disable_signals=True)

        def rec(store, item):
            with self.lock:
                store.append(item)

        for rt in self.TRACTORS:
            rospy.Subscriber("/%s/ground_truth/pose" % rt, PoseStamped, lambda m, rt=rt: rec(
                self.truth[rt], (time.monotonic(), m.header.stamp.to_sec(), m.pose.position.x, m.pose.position.y,
                                 2.0 * math.atan2(m.pose.orientation.z, m.pose.orientation.w))), queue_size=100)
            rospy.Subscriber("/%s/state" % rt, TractorState, lambda m, rt=rt: rec(self.states[rt], (time.monotonic(), m)),
                             queue_size=100)
            rospy.Subscriber("/%s/ecu/status" % rt, EcuStatus, lambda m, rt=rt: rec(self.ecu[rt], (time.monotonic(), m)),
                             queue_size=100)
        rospy.Subscriber("/clock", Clock, lambda m: rec(self.clock, (time.monotonic(), m.clock.to_sec())),
                         queue_size=1000)

        def on_ack(m):
            with self.lock:
                self.acks.setdefault(m.node, []).append((time.monotonic(), m.stamp.to_sec()))
        rospy.Subscriber("/sim/ack", SimAck, on_ack, queue_size=1000)
        rospy.Subscriber("/rosout_agg", Log, lambda m: rec(self.rosout, (time.monotonic(), m.name, m.msg,
                                                                         m.header.stamp.to_sec())), queue_size=1000)

    def subscribe(self, topic, msg_type):
        """Records another topic into self.extra[topic] as (wall, msg)."""
        store = self.extra.setdefault(topic, [])
        self._rospy.Subscriber(topic, msg_type, lambda m: self._append(store, m), queue_size=100)

    def _append(self, store, m):
        with self.lock:
            store.append((time.monotonic(), m))

    def publisher(self, topic, msg_type, timeout=10.0):
        """A publisher to `topic` once some node subscribes to it (so the first message is not lost)."""
        pub = self._rospy.Publisher(topic, msg_type, queue_size=1, latch=True)
        end = time.monotonic() + timeout
        while pub.get_num_connections() == 0 and time.monotonic() < end:
            time.sleep(0.05)  # polling the subscriber's connection
        return pub

    def finish(self):
        """Stops every process, writes the JUnit file, keeps the logs on a failure; exits."""
        if not self._finishing.acquire(blocking=False):
            if self._finisher != threading.get_ident():
                # The other thread (the wall-time guard, or the test's own end) is finishing and ends
                # the process with os._exit once the JUnit file is written: wait for that. Returning
                # would let the main thread end the interpreter, and the daemon guard thread with it,
                # before the file is written.
                threading.Event().wait()
            return  # a signal handler inside this thread's own finish: let that finish go on
        self._finisher = threading.get_ident()
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGCONT)  # a node a test left stopped must see SIGINT
                except ProcessLookupError:
                    pass
                p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        self.report.write()
        failures = self.report.failures()
        print("%s: %d cases, %d failed (logs in %s)" % (self.report.suite, len(self.report.cases), failures,
                                                        self.tmp), flush=True)
        if not failures:
            shutil.rmtree(self.tmp, ignore_errors=True)
        os._exit(1 if failures else 0)  # rospy's threads must not keep the process alive

    # --- observing ------------------------------------------------------------------------------

    def wait_for(self, cond, timeout, period=0.02):
        """Polls cond() (under the recording lock) until true or timeout wall seconds; returns it."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self.lock:
                if cond():
                    return True
            if self.launch is not None and self.launch.poll() is not None:
                break  # the launch ended: nothing will change any more
            time.sleep(period)  # polling the recorded messages
        with self.lock:
            return bool(cond())

    def sim_now(self):
        with self.lock:
            return self.clock[-1][1] if self.clock else 0.0

    def last_state(self, rt):
        with self.lock:
            return self.states[rt][-1][1] if self.states[rt] else None

    def speed_at(self, rt, i):
        """True speed of rt from the ground truth around sample i (m/s, unsigned)."""
        tr = self.truth[rt]
        j = max(0, i - 2)
        dt = tr[i][1] - tr[j][1]
        return math.hypot(tr[i][2] - tr[j][2], tr[i][3] - tr[j][3]) / dt if dt > 0 else float("nan")

    def stop_after(self, rt, sim_t0, eps=0.02, hold=1.0):
        """Sim time of the first ground-truth standstill of rt after sim_t0 (speed below eps m/s for
        `hold` s of sim time), or None. Call under no lock."""
        with self.lock:
            tr = list(self.truth[rt])
        start = None
        for i in range(2, len(tr)):
            if tr[i][1] < sim_t0:
                continue
            j = max(0, i - 2)
            dt = tr[i][1] - tr[j][1]
            v = math.hypot(tr[i][2] - tr[j][2], tr[i][3] - tr[j][3]) / dt if dt > 0 else float("inf")
            if v < eps:
                if start is None:
                    start = tr[j][1]
                if tr[i][1] - start >= hold:
                    return start
            else:
                start = None
        return None

    def moving_again_after(self, rt, sim_t0, eps=0.1):
        """Sim time at which rt drives faster than eps m/s again after sim_t0, or None."""
        with self.lock:
            tr = list(self.truth[rt])
        for i in range(2, len(tr)):
            if tr[i][1] <= sim_t0:
                continue
            dt = tr[i][1] - tr[i - 2][1]
            if dt > 0 and math.hypot(tr[i][2] - tr[i - 2][2], tr[i][3] - tr[i - 2][3]) / dt > eps:
                return tr[i][1]
        return None

    def along_pass(self, rt, state):
        """Distance of rt's latest true position along the pass of `state`, m (call under the lock)."""
        x, y = self.truth[rt][-1][2], self.truth[rt][-1][3]
        sx, sy, ex, ey = state.pass_start.x, state.pass_start.y, state.pass_end.x, state.pass_end.y
        length = math.hypot(ex - sx, ey - sy)
        return ((x - sx) * (ex - sx) + (y - sy) * (ey - sy)) / length if length > 0 else 0.0, length

    def wait_mid_pass(self, rt, fraction=0.4, pass_ordinal=0, timeout=60.0):
        """Waits until rt works pass `pass_ordinal` (T_F 0, not held) at least `fraction` along it;
        returns its last state then, or raises Abort (recorded as a failed case)."""
        def cond():
            if not self.states[rt] or not self.truth[rt]:
                return False
            m = self.states[rt][-1][1]
            if m.turn_state != 0 or m.pass_index != pass_ordinal or m.stopped or m.segment_index < 0:
                return False
            a, length = self.along_pass(rt, m)
            return length > 0 and a >= fraction * length
        ok = self.wait_for(cond, timeout)
        if not self.report.check("%s_mid_pass" % rt, ok, "%s not %.0f %% along pass %d within %.0f s" %
                                 (rt, 100 * fraction, pass_ordinal, timeout)):
            raise Abort()
        return self.last_state(rt)

    def node_pid(self, node):
        """Process id of a ROS node (asked over the master's XML-RPC), or None."""
        try:
            master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
            code, _, uri = master.lookupNode("/fault_harness", node)
            if code != 1:
                return None
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/fault_harness")
            return int(pid) if code == 1 else None
        except (OSError, xmlrpc.client.Error):
            return None

    def rosout_matches(self, node, pattern, since_wall=0.0):
        """rosout messages of `node` matching the regular expression, after since_wall, as
        (wall, text, sim stamp): the stamp is the node's ROS time when it logged (exact sim time)."""
        rx = re.compile(pattern)
        with self.lock:
            return [(w, t, st) for w, n, t, st in self.rosout if n == node and w >= since_wall and rx.search(t)]

    # --- the end --------------------------------------------------------------------------------

    def wait_done(self, timeout):
        """Waits for the recorder to end the launch (both routes done) and returns metrics.json
        (None when missing); records the case `job_completes`."""
        end = time.monotonic() + timeout
        while self.launch.poll() is None and time.monotonic() < end:
            time.sleep(0.1)  # polling the launch's exit
        done = self.launch.poll() is not None
        path = os.path.join(self.out, "metrics.json")
        metrics = None
        if os.path.exists(path):
            with open(path) as f:
                metrics = json.load(f)
        ok = done and metrics is not None and not metrics.get("failure") and all(
            t.get("route_done") for t in metrics.get("tractors", []))
        self.report.check("job_completes", ok, "launch %s, metrics %s, failure %r" % (
            "ended" if done else "still running after %.0f s" % timeout, "written" if metrics else "missing",
            metrics.get("failure") if metrics else None))
        if metrics:
            self.report.measure("total_time", float(metrics.get("total_time", float("nan"))), "s sim")
            info = os.path.join(self.out, "run_info.json")
            if os.path.exists(info):
                with open(info) as f:
                    ri = json.load(f)
                for k in ("wall_time", "real_time_factor"):
                    if k in ri:
                        self.report.measure(k, float(ri[k]), "s" if k == "wall_time" else "x")
        return metrics

    def check_safe_and_covered(self, metrics):
        """The two checks every fault test ends with: no collision, every swath covered once."""
        if metrics is None:
            self.report.check("no_collision", False, "no metrics.json")
            self.report.check("coverage_ok", False, "no metrics.json")
            return
        self.report.check("no_collision", metrics.get("collision") is False,
                          "collision %r, min zone distance %r m" % (metrics.get("collision"),
                                                                   metrics.get("min_zone_distance")))
        cov = metrics.get("swath_coverage", [])
        self.report.check("coverage_ok", metrics.get("coverage_ok") is True and bool(cov) and all(c == 1 for c in cov),
                          "coverage_ok %r, swath coverage %r" % (metrics.get("coverage_ok"), cov))
        self.report.measure("min_zone_distance", float(metrics.get("min_zone_distance", float("nan"))), "m")


def run_test(run, body):
    """Runs body(run) and always finishes the run (Abort or an unexpected error is a failed case)."""
    try:
        body(run)
    except Abort:
        pass
    except Exception as e:  # noqa: BLE001 - any error is a test failure with its text
        import traceback
        traceback.print_exc()
        run.report.check("harness_error", False, "%s: %s" % (type(e).__name__, e))
    run.finish()

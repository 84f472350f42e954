"""Helpers shared by the Python checks of the rostests and system tests: polling with a timeout, the
last message of a topic, event files (JSON lines) an agent writes inside a network namespace and a
checker reads outside, one JUnit case per check function, stopping a test's processes. JUnit files
are written by fault_harness.Report, executables found by fault_harness.tool.

scripts/lib is on PYTHONPATH in the system tests (scripts/lib/systest_env.sh); a rostest check puts
it there from its own path, as the package tests already reach the repository's config/:
    sys.path.insert(0, os.path.join(REPO, "scripts", "lib"))
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time


def wait_for(pred, timeout, what, period=0.02, stop=None):
    """Polls pred() every `period` s until it returns something truthy and returns that. Raises
    AssertionError naming `what` (a text, or a callable giving it when the wait ends, so it can say
    how things stood then) after `timeout` s, or as soon as stop() is true (rospy.is_shutdown)."""
    def text():
        return what() if callable(what) else what
    t0 = time.monotonic()
    while True:
        if stop is not None and stop():
            raise AssertionError("shut down while waiting for %s" % text())
        r = pred()
        if r:
            return r
        if time.monotonic() - t0 >= timeout:
            raise AssertionError("timed out after %.1f s waiting for %s" % (timeout, text()))
        time.sleep(period)  # polling interval


def wait_ros(pred, timeout, what, period=0.01):
    """wait_for in a rospy check: also ends (fails) when ROS shuts down."""
    import rospy
    return wait_for(pred, timeout, what, period, stop=rospy.is_shutdown)


def seconds_until(pred, timeout, what, period=0.01):
    """wait_ros, returning the seconds it took (a reaction time measured by the check)."""
    t0 = time.monotonic()
    wait_ros(pred, timeout, what, period)
    return time.monotonic() - t0


def link_lost_stop_after(proc, command, what, timeout=5.0):
    """Ends `proc` (one end of the radio link) and returns the seconds until `command` (a Latest of
    a CoopCommand topic) says stop for "link lost": the watchdog's reaction time."""
    proc.terminate()
    proc.wait(10)
    return seconds_until(lambda: command.get().stop and command.get().reason == "link lost", timeout, what)


class Latest:
    """The last message of a ROS topic (after rospy.init_node)."""

    def __init__(self, topic, msg_type, queue_size=50):
        import rospy
        self.msg = None
        self.lock = threading.Lock()
        rospy.Subscriber(topic, msg_type, self._cb, queue_size=queue_size)

    def _cb(self, m):
        with self.lock:
            self.msg = m

    def get(self):
        with self.lock:
            return self.msg


class EventLog:
    """Appends events to a JSON lines file, each with its `kind` and CLOCK_MONOTONIC time `t` (the
    same clock in every network namespace, so a checker outside lines up both hosts' files).
    Thread-safe (rospy callbacks): log = EventLog(path); log("cmd", stop=True)."""

    def __init__(self, path):
        self._out = open(path, "a", buffering=1)
        self._lock = threading.Lock()

    def __call__(self, kind, **kw):
        kw.update(t=time.monotonic(), kind=kind)
        with self._lock:
            self._out.write(json.dumps(kw) + "\n")


class Events:
    """Incrementally reads an EventLog file (only whole lines: the writer may be mid-line)."""

    def __init__(self, path):
        self.path, self.pos, self.items = path, 0, []

    def refresh(self):
        if os.path.exists(self.path):
            with open(self.path, "rb") as f:
                f.seek(self.pos)
                data = f.read()
            end = data.rfind(b"\n") + 1
            for line in data[:end].splitlines():
                if line.strip():
                    self.items.append(json.loads(line))
            self.pos += end
        return self.items

    def of(self, kind, after=-1e18, before=1e18):
        """Events of `kind` with after <= t <= before."""
        return [e for e in self.refresh() if e["kind"] == kind and after <= e["t"] <= before]

    def first(self, pred, after=-1e18):
        """The first event at or after `after` for which pred(event) holds, or None."""
        return next((e for e in self.refresh() if e["t"] >= after and pred(e)), None)

    def last(self, kind, pred=None):
        """The latest event of `kind` (for which pred(event) holds, when given), or None."""
        return next((e for e in reversed(self.refresh()) if e["kind"] == kind and (pred is None or pred(e))), None)


def run_case(report, name, fn):
    """Runs fn() as the test case `name` of `report` (fault_harness.Report): passed when it returns,
    failed with the exception's text when it raises. Returns whether it passed."""
    try:
        fn()
    except Exception as e:  # noqa: BLE001 - every failure becomes a JUnit failure
        return report.check(name, False, "%s: %s" % (type(e).__name__, e))
    return report.check(name, True, "")


def agent_or_check(agent, check, parser):
    """main() of a two-host checker: `agent SIDE FILE` runs agent(side, file) inside a namespace;
    anything else is `check --options...`: returns check(parser's options)."""
    if len(sys.argv) >= 2 and sys.argv[1] == "agent":
        agent(sys.argv[2], sys.argv[3])
        return 0
    parser.add_argument("mode")
    return check(parser.parse_args())


def finish_report(report, figures, expected_cases):
    """Records `figures` ({name: value}) as the suite's measurements and writes the JUnit file;
    returns the exit status: 0 only when all `expected_cases` ran and passed."""
    for name, value in sorted(figures.items()):
        report.measure(name, value, "")
    report.write()
    return 0 if report.failures() == 0 and len(report.cases) == expected_cases else 1


def wait_master(timeout, proc=None, env=None):
    """Polls (every 0.2 s) until the ROS master of `env` (default: this process's) answers; False
    after `timeout` s or once `proc` (what starts the master) has exited."""
    deadline = time.monotonic() + timeout
    while subprocess.run(["rosparam", "list"], env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL).returncode:
        if time.monotonic() > deadline or (proc is not None and proc.poll() is not None):
            return False
        time.sleep(0.2)  # polling the master's start
    return True


def stop_processes(procs, timeout):
    """SIGINT to every process still running, up to `timeout` s in all for them to exit, then SIGKILL
    to the rest (to its process group when it leads one: start_new_session=True)."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    deadline = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                p.kill()
            p.wait()


def end_test(report, procs, tmp, stop_timeout=10.0):
    """The end of a system test script: stops `procs` (stop_processes), writes the JUnit file,
    removes `tmp` unless a case failed (then its logs stay and are named); exits 0 / 1."""
    stop_processes(procs, stop_timeout)
    report.write()
    failures = report.failures()
    print("%s: %d cases, %d failed%s" % (report.suite, len(report.cases), failures,
                                         " (logs in %s)" % tmp if failures else ""), flush=True)
    if not failures:
        shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(1 if failures else 0)

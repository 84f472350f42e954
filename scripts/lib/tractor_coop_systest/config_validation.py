"""Config validation at start-up. Two parts, one JUnit file (the first argument):
 1. config_validation_test (tractor_coop_gnss/test/config_validation_test.cpp, built by that package): the
    table of bad configurations, each loaded as the nodes load it, each failing with an error
    naming the parameter.
 2. The real navigator node started with bad parameters (wrong CAN interface name, missing
    scenario, bad scenario values, ...) on a loopback CAN bus that `loopback_can dump` watches:
    it must exit non-zero, name the parameter in its output, and put zero frames on the bus. A
    control run with good parameters must put frames on the same bus (the listener works).
 3. The ECU stub node the same way (cycle period that does not divide the GNSS period, timeouts,
    driver, bus, tractor config, address), with its own control run.
Usage: config_validation_test.sh <junit.xml>

Run by test/config_validation_test.sh: python3 -m tractor_coop_systest.config_validation <junit.xml>
"""
import os
import queue
import signal
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET

from check_util import end_test, wait_master
from fault_harness import Report, free_port, tool
from tractor_coop_systest import REPO

out_file, repo = sys.argv[1], REPO
report = Report("config_validation_test", out_file)
tmp = tempfile.mkdtemp(prefix="tcoop_cfgval.")
procs = []
CAN_NAME = "CAN_NAME:"  # prefix: the output must name the parameter ~can_interface and the value


def case(name, failure):
    """One test case: passed when failure is None."""
    report.check(name, failure is None, failure)


def find(pkg, exe):
    path = tool(pkg, exe)
    return path if path and os.access(path, os.X_OK) else None


def finish():
    end_test(report, procs, tmp, 10)


# ---- 1. the table (gtest) -------------------------------------------------------------------
table = find("tractor_coop_gnss", "config_validation_test")
if table is None:
    case("table.build", "config_validation_test not built (tractor_coop_gnss with CATKIN_ENABLE_TESTING)")
else:
    xml_out = os.path.join(tmp, "table.xml")
    p = subprocess.run([table, "--gtest_output=xml:" + xml_out], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=600)
    print(p.stdout[-6000:])
    try:
        for tc in ET.parse(xml_out).getroot().iter("testcase"):
            fail = tc.find("failure")
            case("table." + tc.get("classname", "") + "." + tc.get("name", ""),
                 None if fail is None else (fail.get("message") or "failed"))
    except (OSError, ET.ParseError) as e:
        case("table.run", "no result from %s (exit %d): %s" % (table, p.returncode, e))

# ---- 2. the navigator node ------------------------------------------------------------------
navigator = find("tractor_coop_nav", "navigator")
dump = find("tractor_coop_can", "loopback_can")
if navigator is None or dump is None:
    case("navigator.build", "navigator or loopback_can not built")
    finish()

port = free_port()  # a private roscore
env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOSTNAME="127.0.0.1",
           ROS_LOG_DIR=os.path.join(tmp, "log"))
procs.append(subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True))
if not wait_master(60, procs[-1], env):
    case("navigator.roscore", "roscore did not come up in 60 s")
    finish()

bus = "cfgcheck_%d" % os.getpid()
listener = subprocess.Popen([dump, "dump", bus], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
procs.append(listener)
lines = queue.Queue()
threading.Thread(target=lambda: [lines.put(l) for l in listener.stdout], daemon=True).start()
first = lines.get(timeout=30)
if not first.startswith("# listening"):
    case("navigator.listener", "loopback_can dump did not start: " + first)
    finish()
frames = []


def drain():
    while True:
        try:
            frames.append(lines.get_nowait())
        except queue.Empty:
            return


def first_frame(proc, timeout=30.0):
    """The first frame line on the bus after drain(), while proc runs, or None after timeout s."""
    drain()
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        try:
            return lines.get(timeout=1.0)
        except queue.Empty:
            pass
    return None


scenario = os.path.join(repo, "config", "scenarios", "adjacent_rectangle.yaml")
bad_scenario = os.path.join(tmp, "bad_spacing.yaml")
with open(bad_scenario, "w") as f:
    f.write("name: bad_spacing\nfield: %s/config/fields/paper.yaml\n"
            "tractors: {rt1: %s/config/tractors/rt1.yaml, rt2: %s/config/tractors/rt2.yaml}\n"
            "formation: {set_spacing: 6.0}\n" % (repo, repo, repo))
bad_order = os.path.join(tmp, "bad_order.yaml")
with open(bad_order, "w") as f:
    f.write("name: bad_order\nfield: %s/config/fields/paper.yaml\nplanner: {order: zigzag}\n"
            "tractors: {rt1: %s/config/tractors/rt1.yaml, rt2: %s/config/tractors/rt2.yaml}\n" % (repo, repo, repo))

def fnv1a(text):
    h = 14695981039346656037
    for byte in text.encode():
        h = ((h ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


# A well-formed progress journal (control/ProgressJournal.cpp format) written by another tractor.
rt2_journal = os.path.join(tmp, "rt2.journal")
body = ("tractor_coop_progress 1\ntractor_id rt2\nroute_fingerprint 1\nsegment_index 3\narc_length 12.5\n"
        "sequence 9\n")
with open(rt2_journal, "w") as f:
    f.write(body + "checksum %016x\n" % fnv1a(body))

good = {"tractor_id": "rt1", "scenario_file": scenario, "can_driver": "loopback", "can_interface": bus}
# (name, parameter overrides (None deletes), text the output must contain)
bad_runs = [
    # A bad CAN interface is reported naming the ROS parameter ~can_interface and the value (the
    # driver's own wording follows): CAN_NAME requires both.
    ("wrong_can_interface_name", {"can_driver": "socketcan", "can_interface": "can0/../etc"}, CAN_NAME + "can0/../etc"),
    ("can_interface_name_too_long", {"can_driver": "socketcan", "can_interface": "can_interface_17c"},
     CAN_NAME + "can_interface_17c"),
    ("socketcan_interface_missing", {"can_driver": "socketcan", "can_interface": "nosuchcan7"}, CAN_NAME + "nosuchcan7"),
    ("loopback_bus_name_invalid", {"can_interface": "can0/../etc"}, CAN_NAME + "can0/../etc"),
    ("empty_can_interface", {"can_interface": ""}, CAN_NAME + "''"),
    ("unknown_can_driver", {"can_driver": "usb"}, "can_driver"),
    ("missing_can_interface", {"can_interface": None}, "can_interface"),
    ("missing_scenario_file_param", {"scenario_file": None}, "scenario_file"),
    ("scenario_file_does_not_exist", {"scenario_file": os.path.join(tmp, "no_such_scenario.yaml")},
     "no_such_scenario.yaml"),
    ("scenario_spacing_below_eq17", {"scenario_file": bad_scenario}, "formation.set_spacing"),
    ("scenario_unknown_pass_order", {"scenario_file": bad_order}, "planner.order"),
    ("unknown_tractor_id", {"tractor_id": "rt3"}, "tractor_id"),
    ("control_period_too_long", {"control_period": 5.0}, "control_period"),
    ("ecu_address_out_of_range", {"ecu_address": 300}, "ecu_address"),
    ("journal_in_missing_directory", {"journal_file": os.path.join(tmp, "no_such_dir", "rt1.journal")}, "journal_file"),
    ("journal_of_another_tractor", {"journal_file": rt2_journal}, "journal_file"),
]


def names(text, expected):
    if expected.startswith(CAN_NAME):
        value = expected[len(CAN_NAME):]
        return value in text and "can_interface" in text
    return expected in text


def node_args(exe, params, node_name):
    # A node name of its own per run: private parameters set with _name:=value stay on the
    # parameter server after the node exits and would leak into the next run.
    args = [exe, "__name:=" + node_name]
    for k, v in params.items():
        if v is None:
            continue
        if isinstance(v, str):
            v = "'%s'" % v if v == "" else v
        args.append("_%s:=%s" % (k, v))
    return args


def navigator_args(params, node_name):
    return node_args(navigator, params, node_name)


def bad_run(who, exe, good_params, name, override, expected):
    """Starts exe with good_params changed by override; passes when it exits non-zero, its output
    names `expected` and it put no frame on the bus first."""
    params = dict(good_params)
    params.update(override)
    drain()
    before = len(frames)
    try:
        p = subprocess.run(node_args(exe, params, who[:3] + "_" + name), env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=60)
        rc, text = p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        rc, text = None, (e.stdout or "")
    # Frames the node sent before it exited are in the listener's queue by now (the loopback bus
    # delivers on send); one more listener read would only wait for nothing.
    drain()
    sent = len(frames) - before
    failure = None
    if rc is None:
        failure = "%s did not exit within 60 s" % who
    elif rc == 0:
        failure = "%s exited 0" % who
    elif not names(text, expected):
        failure = "output does not name %s: %s" % (expected, text.strip()[-600:])
    elif sent:
        failure = "%d CAN frames on the bus before the exit: %s" % (sent, frames[before:before + 3])
    print("%s %s: rc=%s frames=%d; %s" % (who, name, rc, sent, (text.strip().splitlines() or [""])[-1][:300]))
    case(who + "." + name, failure)


def control_run(who, exe, params, node_name):
    """Good parameters: the node must put frames on the bus the listener watches."""
    control = subprocess.Popen(node_args(exe, params, node_name), env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, start_new_session=True)
    procs.append(control)
    seen = first_frame(control)
    if seen:
        print("%s control: first frame %s" % (who, seen.strip()))
    case(who + ".control_good_parameters_send_frames",
         None if seen else "no frame on %s from a %s with good parameters (exit %s)" % (bus, who, control.poll()))
    control.send_signal(signal.SIGINT)
    try:
        control.wait(timeout=20)
    except subprocess.TimeoutExpired:
        control.kill()


for name, override, expected in bad_runs:
    bad_run("navigator", navigator, good, name, override, expected)

# Control: good parameters put command frames on the bus the listener watches.
control_run("navigator", navigator, good, "nav_control")

# A journal of this tractor from another plan (or a completed job) must not block a new job: the
# navigator logs why it does not resume, starts from the beginning (frames on the bus) and journals
# the new job in place of the old record.
old_plan = os.path.join(tmp, "rt1_old_plan.journal")
body = ("tractor_coop_progress 1\ntractor_id rt1\nroute_fingerprint 1\nsegment_index 3\narc_length 12.5\n"
        "sequence 9\ncompleted 1\n")
with open(old_plan, "w") as f:
    f.write(body + "checksum %016x\n" % fnv1a(body))
params = dict(good)
params["journal_file"] = old_plan
fresh = subprocess.Popen(navigator_args(params, "nav_old_journal"), env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, start_new_session=True)
procs.append(fresh)
seen = first_frame(fresh)
fresh.send_signal(signal.SIGINT)
try:
    text = fresh.communicate(timeout=20)[0]
except subprocess.TimeoutExpired:
    fresh.kill()
    text = fresh.communicate()[0]
with open(old_plan) as f:
    journal_now = f.read()
failure = None
if not seen:
    failure = "no frame from a navigator given another plan's journal (exit %s): %s" % (fresh.returncode, text[-400:])
elif "not resumed" not in text:
    failure = "no log line saying why the journal was not resumed: %s" % text[-400:]
elif "route_fingerprint 1\n" in journal_now or "completed 1" in journal_now:
    failure = "the old record was not replaced by the new job's: %s" % journal_now
case("navigator.old_or_completed_journal_is_not_resumed", failure)

# ---- 3. the ECU stub: bad parameters end it before it puts a frame on the bus -------------------
ecu = find("tractor_coop_can", "ecu_stub")
if ecu is None:
    case("ecu_stub.build", "ecu_stub not built")
else:
    ecu_good = {"tractor_config": os.path.join(repo, "config", "tractors", "rt1.yaml"), "bus": bus}
    for name, override, expected in [
        # GNSS epochs fall on ECU cycles: 0.03 s does not divide rt1's gnss.period (0.1 s).
        ("cycle_period_does_not_divide_gnss_period", {"cycle_period": 0.03}, "cycle_period"),
        ("cycle_period_out_of_range", {"cycle_period": 0.5}, "cycle_period"),
        ("command_timeout_not_positive", {"command_timeout": -1.0}, "command_timeout"),
        ("unknown_driver", {"driver": "usb"}, "driver"),
        ("missing_bus", {"bus": None}, "bus"),
        ("tractor_config_does_not_exist", {"tractor_config": os.path.join(tmp, "no_such_tractor.yaml")},
         "no_such_tractor.yaml"),
        ("ecu_address_out_of_range", {"ecu_address": 300}, "ecu_address"),
    ]:
        bad_run("ecu_stub", ecu, ecu_good, name, override, expected)
    control_run("ecu_stub", ecu, ecu_good, "ecu_control")
finish()

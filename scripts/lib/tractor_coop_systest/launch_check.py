"""Every shipped launch file (launch/*.launch, catkin_ws/src/*/launch/*.launch) must load: for each
file and each argument set listed below, `roslaunch --nodes` succeeds and lists the expected
nodes, roslaunch's own check (rlutil.check_roslaunch, what roslaunch-check runs) finds nothing,
every node's executable exists, every file a parameter or argument names exists (the pairing
key excepted: it is made on the tractor), and a field launch file's tractor config is the one
its scenario names. A deliberately broken launch file must be rejected (the checker can fail).
Usage: launch_check_test.sh <junit.xml>

Run by test/launch_check_test.sh: python3 -m tractor_coop_systest.launch_check <junit.xml>
"""
import glob
import os
import subprocess
import sys
import tempfile

import yaml

from fault_harness import Report
from tractor_coop_systest import REPO

out_file, repo = sys.argv[1], REPO
report = Report("launch_check_test", out_file)


def case(name, failure):
    """One test case: passed when failure is None."""
    report.check(name, failure is None, failure)


# Argument sets per launch file and the nodes each must start. Files not listed get one default case.
VARIANTS = {
    "field_rt1.launch": [
        ([], ["/rt1/robot_state_publisher", "/rt1/navigator", "/rt1/gnss_input", "/rt1/link_client"]),
        (["pose_source:=pose", "can_driver:=loopback", "can_interface:=rt1_bench"],
         ["/rt1/robot_state_publisher", "/rt1/navigator", "/rt1/link_client"]),
    ],
    "field_rt2.launch": [
        ([], ["/rt2/robot_state_publisher", "/rt2/navigator", "/rt2/gnss_input", "/tractor_coop_server"]),
        (["pose_source:=pose"], ["/rt2/robot_state_publisher", "/rt2/navigator", "/tractor_coop_server"]),
    ],
    "base_station.launch": [
        ([], ["/coop_markers", "/rviz"]),
        (["rviz:=false"], ["/coop_markers"]),
    ],
}
# Nodes that must NOT be there for an argument set (pose_source:=pose has no gnss_input).
ABSENT = {("field_rt1.launch", 1): ["/rt1/gnss_input"], ("field_rt2.launch", 1): ["/rt2/gnss_input"],
          ("base_station.launch", 1): ["/rviz"]}
NOT_SHIPPED = {"key_file"}  # made on each tractor (tractor_coop_keygen), not in the repo


def run_nodes(path, args):
    p = subprocess.run(["roslaunch", "--nodes", path] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=120)
    return p.returncode, p.stdout


def deep_check(path, args):
    """Loads the launch file as roslaunch does and checks executables and named files."""
    import roslaunch.config
    import roslaunch.xmlloader
    import roslib.packages
    errors = []
    argv = [a for a in args]
    config = roslaunch.config.ROSLaunchConfig()
    loader = roslaunch.xmlloader.XmlLoader()
    loader.load(path, config, argv=argv, verbose=False)
    for node in config.nodes:
        try:
            found = roslib.packages.find_node(node.package, node.type)
        except Exception as e:  # noqa: BLE001 - any lookup failure is a finding
            found = []
            errors.append("node %s: %s" % (node.name, e))
        if not found:
            errors.append("node %s/%s: executable %s/%s not found (built?)" % (node.namespace, node.name, node.package,
                                                                                node.type))
    for name, param in config.params.items():
        value = param.value
        leaf = name.rsplit("/", 1)[-1]
        if isinstance(value, str) and value.startswith("/") and os.path.splitext(value)[1] in (
                ".yaml", ".rviz", ".key", ".urdf", ".launch") and leaf not in NOT_SHIPPED:
            if not os.path.isfile(value):
                errors.append("parameter %s names a missing file %s" % (name, value))
    return config, errors


def scenario_tractor(scenario, tractor_id):
    """The tractor config file a scenario names for `tractor_id`, resolved as Scenario.cpp does."""
    with open(scenario) as f:
        doc = yaml.safe_load(f)
    name = doc["tractors"][tractor_id]
    base = os.path.dirname(scenario)
    for d in (base, os.path.dirname(base)):
        candidate = os.path.join(d, name)
        if os.path.isfile(candidate):
            return os.path.realpath(candidate)
    return None


def check(path, args, expected, absent, label):
    rc, text = run_nodes(path, args)
    if rc != 0:
        return "roslaunch --nodes exited %d:\n%s" % (rc, text[-2000:])
    listed = set(line.strip() for line in text.splitlines() if line.startswith("/"))
    missing = [n for n in expected if n not in listed]
    if missing:
        return "roslaunch --nodes does not list %s (listed: %s)" % (missing, sorted(listed))
    extra = [n for n in absent if n in listed]
    if extra:
        return "roslaunch --nodes lists %s, which this argument set must not start" % extra
    if not args:
        import roslaunch.rlutil
        err = roslaunch.rlutil.check_roslaunch(path)
        if err:
            return "roslaunch check: %s" % err
    try:
        config, errors = deep_check(path, args)
    except Exception as e:  # noqa: BLE001
        return "loading %s %s: %s" % (label, args, e)
    if errors:
        return "; ".join(errors)
    base = os.path.basename(path)
    if base.startswith("field_rt"):
        tid = base[len("field_"):-len(".launch")]
        nav = "/%s/navigator/" % tid
        scenario = config.params[nav + "scenario_file"].value
        tractor = None
        for node_ns in ("/%s/gnss_input/" % tid,):
            if node_ns + "tractor_config" in config.params:
                tractor = config.params[node_ns + "tractor_config"].value
        if tractor is not None:
            named = scenario_tractor(scenario, tid)
            if named != os.path.realpath(tractor):
                return "tractor_config %s is not the %s config the scenario names (%s)" % (tractor, tid, named)
        if config.params[nav + "tractor_id"].value != tid:
            return "navigator tractor_id is %s, not %s" % (config.params[nav + "tractor_id"].value, tid)
    return None


files = sorted(glob.glob(os.path.join(repo, "launch", "*.launch")) +
               glob.glob(os.path.join(repo, "catkin_ws", "src", "*", "launch", "*.launch")))
if not files:
    case("no_launch_files", "no launch files found under %s" % repo)
for path in files:
    base = os.path.basename(path)
    rel = os.path.relpath(path, repo)
    for i, (args, expected) in enumerate(VARIANTS.get(base, [([], [])])):
        label = rel + ("" if not args else " " + " ".join(args))
        try:
            failure = check(path, args, expected, ABSENT.get((base, i), []), label)
        except Exception as e:  # noqa: BLE001 - a crash of the check is a failed case
            failure = "check crashed: %r" % e
        case(label, failure)

# The checker itself must fail on a broken launch file: an unknown executable and a missing file.
with tempfile.TemporaryDirectory() as tmp:
    broken = os.path.join(tmp, "broken.launch")
    with open(broken, "w") as f:
        f.write('<launch>\n  <node name="n" pkg="tractor_coop_nav" type="no_such_navigator">\n'
                '    <param name="scenario_file" value="$(dirname)/no_such_scenario.yaml"/>\n  </node>\n</launch>\n')
    try:
        _, errors = deep_check(broken, [])
    except Exception as e:  # noqa: BLE001
        errors = [str(e)]
    wanted = ["no_such_navigator", "no_such_scenario.yaml"]
    miss = [w for w in wanted if not any(w in e for e in errors)]
    case("checker_rejects_broken_launch",
         None if not miss else "checker did not report %s (errors: %s)" % (miss, errors))

report.write()
print("launch_check_test: %d cases, %d failed" % (len(report.cases), report.failures()))
sys.exit(1 if report.failures() else 0)

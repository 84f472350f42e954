"""Fault test: the navigator killed with SIGKILL mid-pass and respawned by roslaunch
resumes from its durable progress journal on the right pass and position. One tractor (rt1) on
wall time: the stub ECU (plant + GNSS) on a loopback CAN bus and the navigator (respawn="true",
~journal_file). A short job: pass (20 m), reversing U-turn, pass. The navigator is killed 40 %
into the first pass. Asserts: the journal at the kill holds that pass and a position at most 1 m
behind the tractor; the respawned navigator reports the same pass; the ECU held the tractor while
no commands came; the job then completes with every segment worked in order; the ground truth
covers each pass lane end to end (no swath skipped) and never goes back along the interrupted
pass by more than 0.3 m (no swath worked twice beyond the overlap). Two tractors, collisions and
the lock-step sim clock are not part of it. Usage: navigator_resume_test.sh <junit.xml>

Run by test/navigator_resume_test.sh: python3 -m tractor_coop_systest.navigator_resume <junit.xml>
"""
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

from check_util import end_test, wait_master
from fault_harness import Report, free_port, tool
from tractor_coop_systest import REPO

out_file, repo = sys.argv[1], REPO

report = Report("navigator_resume_test", out_file)
tmp = tempfile.mkdtemp(prefix="tcoop_resume.")
procs = []


def finish():
    end_test(report, procs, tmp, 15)


check = report.check

job_tool = tool("tractor_coop_sim", "tractor_coop_job")
if not (job_tool and os.access(job_tool, os.X_OK)):
    check("setup", False, "tractor_coop_job (tractor_coop_sim) not built")
    finish()

scenario = os.path.join(tmp, "resume_job.yaml")
with open(scenario, "w") as f:
    f.write("name: resume_job\ndescription: RT1 alone, 2 swaths of 20 m (navigator_resume_test)\nmode: single\n"
            "field: {type: rectangle, row_length: 20.0, swaths: 2, swath_width: 2.2, headland_depth: 7.0}\n"
            "planner: {order: adjacent, require_turns_inside: false}\n"
            "tractors: {rt1: %s/config/tractors/rt1.yaml}\nsim: {seed: 3}\n" % repo)
pose = subprocess.run([job_tool, "start-pose", scenario, "rt1"], stdout=subprocess.PIPE, text=True).stdout.split()
start = {k.lstrip("_"): v for k, v in (a.split(":=") for a in pose)}
journal = os.path.join(tmp, "rt1.journal")
bus = "resume_%d" % os.getpid()
launch = os.path.join(tmp, "resume.launch")


def params(**kv):
    """<param> lines of a node in the launch file."""
    return "".join('      <param name="%s" value="%s"/>\n' % item for item in kv.items())


with open(launch, "w") as f:
    f.write('<launch>\n  <group ns="rt1">\n'
            '    <node name="ecu_stub" pkg="tractor_coop_can" type="ecu_stub" required="true" output="screen">\n' +
            params(driver="loopback", bus=bus, tractor_config=repo + "/config/tractors/rt1.yaml", seed=3,
                   **{k: float(start[k]) for k in ("start_x", "start_y", "start_yaw")}) +
            '    </node>\n'
            '    <node name="navigator" pkg="tractor_coop_nav" type="navigator" respawn="true" respawn_delay="1.0" '
            'output="screen">\n' +
            params(tractor_id="rt1", scenario_file=scenario, can_driver="loopback", can_interface=bus,
                   journal_file=journal) +
            '    </node>\n  </group>\n</launch>\n')

port = free_port()
os.environ.update(ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOSTNAME="127.0.0.1",
                  ROS_LOG_DIR=os.path.join(tmp, "log"))
log = open(os.path.join(tmp, "roslaunch.log"), "w")
procs.append(subprocess.Popen(["roslaunch", "-p", str(port), launch], stdout=log, stderr=subprocess.STDOUT,
                              start_new_session=True))
if not wait_master(60, procs[-1]):
    check("setup", False, "roslaunch / roscore did not come up (see %s)" % log.name)
    finish()

import rospy  # noqa: E402 - after ROS_MASTER_URI is set
from geometry_msgs.msg import PoseStamped  # noqa: E402
from tractor_coop_msgs.msg import TractorState  # noqa: E402

rospy.init_node("navigator_resume_check", anonymous=True, disable_signals=True)

lock = threading.Lock()
states, truth = [], []
rospy.Subscriber("/rt1/state", TractorState, lambda m: (lock.acquire(), states.append((time.monotonic(), m)),
                                                        lock.release()))
rospy.Subscriber("/rt1/ground_truth/pose", PoseStamped,
                 lambda m: (lock.acquire(), truth.append((time.monotonic(), m.pose.position.x, m.pose.position.y)),
                            lock.release()))


def navigator_pid():
    p = subprocess.run(["rosnode", "info", "/rt1/navigator"], stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL, text=True)
    m = re.search(r"Pid: (\d+)", p.stdout)
    return int(m.group(1)) if m else None


def wait_for(cond, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        with lock:
            if cond():
                return True
        time.sleep(0.1)  # polling the recorded messages
    with lock:
        return cond()


# First pass under way: 40 % along it by the ground truth.
ok = wait_for(lambda: states and states[-1][1].segment_index == 0 and states[-1][1].pass_end.x != 0.0, 60)
if not check("starts_first_pass", ok, "no state on the first pass within 60 s"):
    finish()
with lock:
    first = states[-1][1]
x0, x1 = first.pass_start.x, first.pass_end.x
direction = 1.0 if x1 >= x0 else -1.0
along = lambda x: (x - x0) * direction  # noqa: E731
length = abs(x1 - x0)
ok = wait_for(lambda: truth and along(truth[-1][1]) >= 0.4 * length, 120)
if not check("reaches_40_percent", ok, "the tractor did not get 40 %% along the first pass (%.1f m)" % length):
    finish()
pid = navigator_pid()
if not check("navigator_pid", pid is not None, "rosnode info gave no pid for /rt1/navigator"):
    finish()
with lock:
    kill_time = time.monotonic()
    kill_truth = along(truth[-1][1])
    kill_segment = states[-1][1].segment_index
    kill_pass = states[-1][1].pass_index
os.kill(pid, signal.SIGKILL)

with open(journal) as f:
    text = f.read()
j_seg = int(re.search(r"segment_index (\d+)", text).group(1))
j_arc = float(re.search(r"arc_length (\S+)", text).group(1))
check("journal_holds_the_pass", j_seg == kill_segment,
      "journal segment %d, the navigator was on segment %d" % (j_seg, kill_segment))
# Journal every 0.5 m of the vehicle's own progress; the ground truth leads the pose estimate a little.
check("journal_position_close_behind", kill_truth - 1.0 <= j_arc <= kill_truth + 0.3,
      "journal s = %.2f m, tractor at %.2f m along the pass" % (j_arc, kill_truth))

# The ECU holds the tractor while commands are missing: standstill before the respawned navigator moves it.
new_pid = None
end = time.monotonic() + 30
while time.monotonic() < end:
    new_pid = navigator_pid()
    if new_pid not in (None, pid):
        break
    time.sleep(0.2)
check("respawned_by_roslaunch", new_pid not in (None, pid), "no new navigator process within 30 s")
ok = wait_for(lambda: any(t > kill_time + 0.5 and m.segment_index >= 0 for t, m in states), 30)
with lock:
    after = [m for t, m in states if t > kill_time + 0.5]
check("resumes_on_the_same_pass", bool(after) and after[0].segment_index == kill_segment and
      after[0].pass_index == kill_pass,
      "first state after the respawn: segment %s pass %s (killed on segment %d pass %d)" %
      (after[0].segment_index if after else None, after[0].pass_index if after else None, kill_segment, kill_pass))
with lock:
    gap = [along(x) for t, x, y in truth if kill_time + 1.0 <= t <= kill_time + 2.0]
check("ecu_held_the_tractor", len(gap) > 2 and max(gap) - min(gap) < 0.6,
      "the tractor moved %.2f m between 1 and 2 s after the kill" % ((max(gap) - min(gap)) if gap else float("nan")))

ok = wait_for(lambda: states and states[-1][1].route_done, 300)
check("job_completes", ok, "route not done within 300 s of the respawn")

with lock:
    seq = [m.segment_index for t, m in states]
    last = seq[-1] if seq else -1
    order_ok = all(b >= a for a, b in zip(seq, seq[1:]))
    check("segments_in_order", order_ok and set(seq) == set(range(last + 1)),
          "segment indices seen: %s" % sorted(set(seq)))
    # Per pass (from the states' pass geometry), the ground truth inside that pass's lane: within
    # 0.5 m of the pass line and between its ends. By geometry, not by the reported segment: the
    # state is the commanded view, a dead time (1.8 s) ahead of the tractor.
    passes = {}
    for (t, m) in states:
        if m.turn_state == 0 and m.segment_index >= 0:
            passes.setdefault(m.segment_index, (m.pass_start.x, m.pass_start.y, m.pass_end.x, m.pass_end.y))
    lanes = {seg: [] for seg in passes}
    for seg, (sx, sy, ex, ey) in passes.items():
        plen = math.hypot(ex - sx, ey - sy)
        ux, uy = (ex - sx) / plen, (ey - sy) / plen
        for t, x, y in truth:
            a = (x - sx) * ux + (y - sy) * uy
            lat = abs(-(x - sx) * uy + (y - sy) * ux)
            if lat < 0.5 and -0.5 <= a <= plen + 0.5:
                lanes[seg].append(a)
for seg in sorted(passes):
    sx, sy, ex, ey = passes[seg]
    plen = math.hypot(ex - sx, ey - sy)
    a = lanes[seg]
    covered = bool(a) and min(a) <= 0.5 and max(a) >= plen - 0.1
    check("pass_%d_covered" % seg, covered, "ground truth along pass %d spans %s..%s of %.1f m" %
          (seg, "%.2f" % min(a) if a else "-", "%.2f" % max(a) if a else "-", plen))
    if seg == kill_segment:
        # The pass the kill interrupted: never driven back along (the turns' planned back-up legs
        # are on other passes' ends, so only this one is checked).
        back = 0.0
        peak = -1e9
        for v in a:
            peak = max(peak, v)
            back = max(back, peak - v)
        check("killed_pass_not_reworked", back <= 0.3, "went %.2f m back along pass %d" % (back, seg))
finish()

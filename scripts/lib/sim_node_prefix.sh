#!/usr/bin/env bash
# launch-prefix helper of the simulation launch files (launch/sim_*.launch).
#   sim_node_prefix.sh start-pose SCENARIO ID -- NODE ARGS...  runs the node with the tractor's planned
#       start pose as private parameters (_start_x:=... _start_y:=... _start_yaw:=...)
#   sim_node_prefix.sh key FILE -- NODE ARGS...  makes the pairing key FILE if it does not exist yet
#       (under a lock: both link nodes start together), then runs the node
#   sim_node_prefix.sh wait-participants PARAM -- NODE ARGS...  (for the sim clock) waits until every node
#       named in the list parameter PARAM has advertised /sim/ack, then runs NODE. A participant creates
#       its timer right after that, at sim time 0, so the clock's first tick fires every participant's
#       timer once and each acknowledges it; a participant whose timer was created after the first tick
#       would wait for the next tick, which the clock only gives once everybody has acknowledged.
#   sim_node_prefix.sh lcm-log URL FILE -- IGNORED...  runs lcm-logger on the link's URL into FILE instead
#       of the node roslaunch names (roslaunch needs a node type; this records the LCM traffic)
set -euo pipefail
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian python3 and the ROS tools first
# A package's executable (Debian's ROS has no rosrun).
tool() { catkin_find --first-only --libexec "$1" "$2" || { echo "sim_node_prefix.sh: $2 of $1 not built" >&2; exit 2; }; }
cmd="${1:-}"
case "$cmd" in
  start-pose)
    scenario="$2"; id="$3"; shift 3
    [ "${1:-}" = "--" ] && shift
    pose=$("$(tool tractor_coop_sim tractor_coop_job)" start-pose "$scenario" "$id")
    # shellcheck disable=SC2086
    exec "$@" $pose
    ;;
  key)
    key="$2"; shift 2
    [ "${1:-}" = "--" ] && shift
    mkdir -p "$(dirname "$key")"
    (
      flock 9
      [ -s "$key" ] || "$(tool tractor_coop_link tractor_coop_keygen)" "$key" >/dev/null
    ) 9>"$key.lock"
    exec "$@"
    ;;
  wait-participants)
    param="$2"; shift 2
    [ "${1:-}" = "--" ] && shift
    /usr/bin/python3 - "$param" <<'PY'
import sys, time
import rosgraph
param = sys.argv[1]
master = rosgraph.Master("/sim_clock_starter")
names = set(master.getParam(param))
deadline = time.monotonic() + 120.0
while True:
    pubs, _, _ = master.getSystemState()
    ack = set(n for t, nodes in pubs if t == "/sim/ack" for n in nodes)
    missing = names - ack
    if not missing:
        break
    if time.monotonic() > deadline:
        sys.exit("sim_node_prefix.sh: participants never came up: " + " ".join(sorted(missing)))
    time.sleep(0.2)  # polling the master, with a deadline
time.sleep(0.5)  # grace for the few statements between advertising /sim/ack and creating the timer
PY
    exec "$@"
    ;;
  lcm-log)
    url="$2"; file="$3"
    exec lcm-logger --lcm-url="$url" --force "$file"
    ;;
  *)
    echo "usage: sim_node_prefix.sh start-pose SCENARIO ID -- NODE... | key FILE -- NODE... | lcm-log URL FILE -- ..." >&2
    exit 2
    ;;
esac

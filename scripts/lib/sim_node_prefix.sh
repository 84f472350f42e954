#!/usr/bin/env bash
# launch-prefix helper of the simulation launch files (launch/sim_*.launch).
#   sim_node_prefix.sh key FILE -- NODE ARGS...  makes the pairing key FILE if it does not exist yet
#       (under a lock: both link nodes start together), then runs the node
#   sim_node_prefix.sh wait-ready PARAM -- NODE ARGS...  (for the sim clock) waits until every marker in
#       the list parameter PARAM ("pub|sub TOPIC NODE": NODE publishes / subscribes TOPIC) is registered
#       with the master, then runs NODE. Each marker is the last registration a participant makes
#       before it creates its timer: a timer created before the clock's first tick fires on that tick,
#       one created after it waits for the next tick, which the clock only gives once every participant
#       has acknowledged: a deadlock at start (see docs/main_job.md).
#   sim_node_prefix.sh lcm-log URL FILE -- IGNORED...  runs link_recorder on the link's URL into FILE
#       instead of the node roslaunch names (roslaunch needs a node type; this records the LCM traffic
#       in LCM's log format through the link's hardened udpm parser: lcm-logger's liblcm receive path
#       is crashed by one datagram, docs/link.md)
set -euo pipefail
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian python3 and the ROS tools first
# A package's executable (Debian's ROS has no rosrun).
tool() { catkin_find --first-only --libexec "$1" "$2" || { echo "sim_node_prefix.sh: $2 of $1 not built" >&2; exit 2; }; }
cmd="${1:-}"
case "$cmd" in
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
  wait-ready)
    param="$2"; shift 2
    [ "${1:-}" = "--" ] && shift
    /usr/bin/python3 - "$param" <<'PY'
import sys, time
import rosgraph
param = sys.argv[1]
master = rosgraph.Master("/sim_clock_starter")
markers = [m.split() for m in master.getParam(param)]
deadline = time.monotonic() + 120.0
while True:
    pubs, subs, _ = master.getSystemState()
    table = {"pub": {t: set(n) for t, n in pubs}, "sub": {t: set(n) for t, n in subs}}
    missing = [" ".join(m) for m in markers if m[2] not in table[m[0]].get(m[1], set())]
    if not missing:
        break
    if time.monotonic() > deadline:
        sys.exit("sim_node_prefix.sh: participants not ready within 120 s: " + "; ".join(missing))
    time.sleep(0.2)  # polling the master, with a deadline
time.sleep(0.2)  # the registration returned; the timer is created by the next statement
PY
    exec "$@"
    ;;
  lcm-log)
    url="$2"; file="$3"
    exec "$(tool tractor_coop_link link_recorder)" "$url" "$file"
    ;;
  *)
    echo "usage: sim_node_prefix.sh key FILE -- NODE... | lcm-log URL FILE -- ..." >&2
    exit 2
    ;;
esac

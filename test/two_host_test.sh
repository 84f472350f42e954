#!/usr/bin/env bash
# Two tractor computers on one machine: network namespaces tcoop_rt1 and tcoop_rt2 joined by a
# veth pair, each with its own roscore. RT1 runs link_client, RT2 runs link_relay; they talk over
# LCM multicast (ttl=1, multicast route on the veth) with the authenticated link. two_host_check.py
# drives it: state and commands flow both ways, the veth goes down (both sides report link lost
# and command stop within the watchdog time), comes back (both resume after resume_after_s), and
# an lcm-logger recording replayed with lcm-logplayer is rejected by the live link but seen by a
# plain LCM subscriber, and a rogue RT1 with another key is rejected (bad_tag). Needs root (ip netns). Usage: two_host_test.sh <junit.xml>
set -u
OUT=$(realpath -m "${1:-/tmp/two_host_test.xml}")
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/.." && pwd)
NS1=tcoop_rt1; NS2=tcoop_rt2; V1=tcoop_v1; V2=tcoop_v2
IP1=10.77.0.1; IP2=10.77.0.2
URL="udpm://239.255.76.67:7667?ttl=1"
PY=/usr/bin/python3
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH
source "$REPO/scripts/lib/netns.sh"

junit_error() {  # one failed testcase when the test cannot even start
  cat > "$OUT" <<XML
<?xml version="1.0" encoding="utf-8"?>
<testsuite name="two_host_test" tests="1" failures="1" errors="0" skipped="0">
  <testcase classname="two_host_test" name="setup"><failure message="$1">$1</failure></testcase>
</testsuite>
XML
  echo "two_host_test: $1" >&2
  exit 1
}

# ROS environment: inherited from scripts/test, else the repo's (or $TCOOP_WS's) devel space.
if ! rospack find tractor_coop_link > /dev/null 2>&1; then
  for ws in "${TCOOP_WS:-}" "$REPO/catkin_ws"; do
    [ -n "$ws" ] && [ -f "$ws/devel/setup.bash" ] && { source "$ws/devel/setup.bash"; break; }
  done
fi
rospack find tractor_coop_link > /dev/null 2>&1 || junit_error "tractor_coop_link not found: build and source the workspace"
[ "$(id -u)" -eq 0 ] || junit_error "needs root for ip netns"
bin() { catkin_find --first-only --libexec tractor_coop_link "$1" 2> /dev/null; }
KEYGEN=$(bin tractor_coop_keygen); CLIENT=$(bin link_client); RELAY=$(bin link_relay)
for b in "$KEYGEN" "$CLIENT" "$RELAY"; do [ -x "$b" ] || junit_error "link executables not built (keygen, link_client, link_relay)"; done
$PY -c "import rospy, diagnostic_msgs.msg, tractor_coop_msgs.msg" 2> /dev/null || junit_error "python3 ROS modules missing (python3-diagnostic-msgs?)"

TMP=$(mktemp -d /tmp/tcoop_two_host.XXXXXX)
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill -INT "$pid" 2> /dev/null; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null
  done
  netns_teardown $NS1 $NS2 $V1
  rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Leftovers of an earlier run are removed first (scripts/lib/netns.sh).
netns_setup $NS1 $NS2 $V1 $V2 $IP1 $IP2 || junit_error "network namespace set-up failed"

"$KEYGEN" "$TMP/pair.key" > /dev/null || junit_error "keygen failed"
export ROS_HOME=$TMP/ros ROS_LOG_DIR=$TMP/ros/log

inns() {  # inns <ns> <ip> <log> cmd...: runs cmd in the namespace with that side's ROS master
  local ns=$1 ip=$2 log=$3; shift 3
  # Each "computer" has its own ROS_HOME: the two roscores on port 11311 must not share
  # roscore-11311.pid and the log directory (a rare start-up race seen in CI).
  ip netns exec "$ns" env ROS_MASTER_URI="http://$ip:11311" ROS_IP="$ip" ROS_HOSTNAME="$ip" \
    ROS_HOME="$TMP/ros_$ns" ROS_LOG_DIR="$TMP/ros_$ns/log" "$@" > "$log" 2>&1 &
  PIDS+=($!)
}

inns $NS1 $IP1 "$TMP/roscore1.log" roscore -p 11311
inns $NS2 $IP2 "$TMP/roscore2.log" roscore -p 11311
for ns_ip in "$NS1 $IP1" "$NS2 $IP2"; do
  set -- $ns_ip
  netns_wait_master $1 $2 30 || junit_error "roscore in $1 did not come up within 30 s: $(tail -n 5 "$TMP/roscore${1: -1}.log" | tr '\n' ' ')"
done

LINK=(_key_file:="$TMP/pair.key" _lcm_url:="$URL" _watchdog_timeout_s:=0.5 _resume_after_s:=1.0)
inns $NS2 $IP2 "$TMP/lcm_logger_rt2.log" lcm-logger --lcm-url="$URL" -c 'TRACTOR_COOP/.*' -f "$TMP/link.lcmlog"
inns $NS1 $IP1 "$TMP/link_client.log" "$CLIENT" __ns:=/rt1 "${LINK[@]}"
inns $NS2 $IP2 "$TMP/link_relay.log" "$RELAY" __ns:=/rt2 "${LINK[@]}"
LOGGER_PID=${PIDS[2]}
inns $NS1 $IP1 "$TMP/agent_rt1.log" $PY "$HERE/two_host_check.py" agent rt1 "$TMP/events_rt1.jsonl"
inns $NS2 $IP2 "$TMP/agent_rt2.log" $PY "$HERE/two_host_check.py" agent rt2 "$TMP/events_rt2.jsonl"

$PY "$HERE/two_host_check.py" check --out "$OUT" --dir "$TMP" --ns1 $NS1 --ns2 $NS2 --veth1 $V1 --veth2 $V2 \
  --url "$URL" --logger-pid "$LOGGER_PID" --watchdog 0.5 --resume 1.0 --ip1 $IP1 --client "$CLIENT" --keygen "$KEYGEN"
rc=$?
if [ $rc -ne 0 ]; then
  for f in link_client link_relay agent_rt1 agent_rt2; do echo "---- $f.log (tail)"; tail -n 30 "$TMP/$f.log"; done
fi
exit $rc

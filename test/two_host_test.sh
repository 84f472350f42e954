#!/usr/bin/env bash
# Two tractor computers on one machine: network namespaces tcoop_rt1 and tcoop_rt2 joined by a
# veth pair, each with its own roscore. RT1 runs link_client, RT2 runs link_relay; they talk over
# LCM multicast (ttl=1, multicast route on the veth) with the authenticated link. two_host_check.py
# drives it: state and commands flow both ways, the veth goes down (both sides report link lost
# and command stop within the watchdog time), comes back (both resume after resume_after_s), and
# a link_recorder recording (LCM log format, received through the link's hardened udpm parser, not
# liblcm) replayed with lcm-logplayer is rejected by the live link but seen by a plain recorder, and a rogue RT1 with another key is rejected (bad_tag). Needs root (ip netns). Usage: two_host_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" two_host_test
source "$REPO/scripts/lib/netns.sh"
HERE=$REPO/test
NS1=tcoop_rt1; NS2=tcoop_rt2; V1=tcoop_v1; V2=tcoop_v2
IP1=10.77.0.1; IP2=10.77.0.2
URL="udpm://239.255.76.67:7667?ttl=1"
PY=/usr/bin/python3

rospack find tractor_coop_link > /dev/null 2>&1 || systest_setup_failed "tractor_coop_link not found: build and source the workspace"
[ "$(id -u)" -eq 0 ] || systest_setup_failed "needs root for ip netns"
bin() { catkin_find --first-only --libexec tractor_coop_link "$1" 2> /dev/null; }
KEYGEN=$(bin tractor_coop_keygen); CLIENT=$(bin link_client); RELAY=$(bin link_relay); RECORDER=$(bin link_recorder)
for b in "$KEYGEN" "$CLIENT" "$RELAY" "$RECORDER"; do [ -x "$b" ] || systest_setup_failed "link executables not built (keygen, link_client, link_relay, link_recorder)"; done
$PY -c "import rospy, diagnostic_msgs.msg, tractor_coop_msgs.msg" 2> /dev/null || systest_setup_failed "python3 ROS modules missing (python3-diagnostic-msgs?)"

NETNS_TMP=$(mktemp -d /tmp/tcoop_two_host.XXXXXX); TMP=$NETNS_TMP
cleanup() {
  netns_stop_all
  netns_teardown $NS1 $NS2 $V1
  rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Leftovers of an earlier run are removed first (scripts/lib/netns.sh).
netns_setup $NS1 $NS2 $V1 $V2 $IP1 $IP2 || systest_setup_failed "network namespace set-up failed"

"$KEYGEN" "$TMP/pair.key" > /dev/null || systest_setup_failed "keygen failed"
export ROS_HOME=$TMP/ros ROS_LOG_DIR=$TMP/ros/log

netns_run $NS1 $IP1 "$TMP/roscore1.log" roscore -p 11311
netns_run $NS2 $IP2 "$TMP/roscore2.log" roscore -p 11311
for ns_ip in "$NS1 $IP1" "$NS2 $IP2"; do
  set -- $ns_ip
  netns_wait_master $1 $2 30 || systest_setup_failed "roscore in $1 did not come up within 30 s: $(tail -n 5 "$TMP/roscore${1: -1}.log" | tr '\n' ' ')"
done

LINK=(_key_file:="$TMP/pair.key" _lcm_url:="$URL" _watchdog_timeout_s:=0.5 _resume_after_s:=1.0)
netns_run $NS2 $IP2 "$TMP/recorder_rt2.log" "$RECORDER" "$URL" "$TMP/link.lcmlog"
netns_run $NS1 $IP1 "$TMP/link_client.log" "$CLIENT" __ns:=/rt1 "${LINK[@]}"
netns_run $NS2 $IP2 "$TMP/link_relay.log" "$RELAY" __ns:=/rt2 "${LINK[@]}"
LOGGER_PID=${NETNS_PIDS[2]}
netns_run $NS1 $IP1 "$TMP/agent_rt1.log" $PY "$HERE/two_host_check.py" agent rt1 "$TMP/events_rt1.jsonl"
netns_run $NS2 $IP2 "$TMP/agent_rt2.log" $PY "$HERE/two_host_check.py" agent rt2 "$TMP/events_rt2.jsonl"

$PY "$HERE/two_host_check.py" check --out "$OUT" --dir "$TMP" --ns1 $NS1 --ns2 $NS2 --veth1 $V1 --veth2 $V2 \
  --url "$URL" --logger-pid "$LOGGER_PID" --watchdog 0.5 --resume 1.0 --ip1 $IP1 --client "$CLIENT" --keygen "$KEYGEN" --recorder "$RECORDER"
rc=$?
if [ $rc -ne 0 ]; then
  for f in link_client link_relay agent_rt1 agent_rt2; do echo "---- $f.log (tail)"; tail -n 30 "$TMP/$f.log"; done
fi
exit $rc

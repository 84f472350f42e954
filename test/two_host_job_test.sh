#!/usr/bin/env bash
# Fault test: link loss and return during a headland turn, two tractor computers, full stack.
# Network namespaces tcoop_job1 (RT1) and tcoop_job2 (RT2) joined by a veth pair
# (scripts/lib/netns.sh), a ROS master in each, and in each one tractor's half of the stack on its
# own lock-step sim clock at the same fixed rate (launch/sim_host_rt1.launch: stub ECU, navigator,
# link_client; launch/sim_host_rt2.launch: stub ECU, navigator, cooperation server); the link is LCM
# over the veth (ttl=1). The job is config/scenarios/test_short_pair.yaml. An agent in each
# namespace (python3 -m tractor_coop_systest.two_host_job agent) records that host's ground truth,
# states, commands and link state with CLOCK_MONOTONIC times (the same in every namespace); the
# checker outside waits until both tractors are in the headland turn, takes the veth down for ~3 s,
# asserts both stop (true speed 0) within the derived bound and stay stopped, takes it up, asserts
# both resume and the job completes, then merges both hosts' samples on the monotonic clock and runs
# the core's RunRecorder over them (tractor_coop_job record): no collision, every swath once. Needs
# root.
# Usage: two_host_job_test.sh <junit.xml>   (rate: $TCOOP_TWO_HOST_RATE, default 4)
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" two_host_job_test
source "$REPO/scripts/lib/netns.sh"
NS1=tcoop_job1; NS2=tcoop_job2; V1=tcoop_jv1; V2=tcoop_jv2
IP1=10.78.0.1; IP2=10.78.0.2
URL="udpm://239.255.76.67:7667?ttl=1"  # each namespace has its own network: no clash with other runs
RATE=${TCOOP_TWO_HOST_RATE:-4}
PY=/usr/bin/python3

rospack find tractor_coop_sim > /dev/null 2>&1 || systest_setup_failed "tractor_coop_sim not found: build and source the workspace"
[ "$(id -u)" -eq 0 ] || systest_setup_failed "needs root for ip netns"
KEYGEN=$(catkin_find --first-only --libexec tractor_coop_link tractor_coop_keygen 2> /dev/null)
JOB=$(catkin_find --first-only --libexec tractor_coop_sim tractor_coop_job 2> /dev/null)
[ -x "$KEYGEN" ] || systest_setup_failed "tractor_coop_keygen not built"
{ [ -x "$JOB" ] && "$JOB" --help | grep -q "record FILE"; } || systest_setup_failed "tractor_coop_job with 'record' not built"
$PY -c "import rospy, geometry_msgs.msg, tractor_coop_msgs.msg" 2> /dev/null ||
  systest_setup_failed "python3 ROS modules missing (tractor_coop_msgs)"

NETNS_TMP=$(mktemp -d /tmp/tcoop_two_host_job.XXXXXX); TMP=$NETNS_TMP
cleanup() {
  netns_stop_all
  netns_teardown $NS1 $NS2 $V1
  [ "${KEEP_TMP:-0}" = 1 ] || rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

stage() { echo "two_host_job_test: [${SECONDS} s] $*"; }
stage "checks done"
netns_setup $NS1 $NS2 $V1 $V2 $IP1 $IP2 || systest_setup_failed "network namespace set-up failed"
"$KEYGEN" "$TMP/pair.key" > /dev/null || systest_setup_failed "keygen failed"

# Everything starts at once (start-up is most of the wall time on a loaded machine): a bare master
# per host (rosmaster: one Python start instead of roscore's two, and no rosout needed), the agents
# (rospy waits for its master), and the two hosts (roslaunch --wait, given the run id a roscore would
# have set: without one it waits for /run_id on the master). Nothing moves before the link is
# healthy, i.e. before both hosts are up, so the agents see the whole job. The loopback CAN buses
# are unix sockets in one directory of the shared file system: the run id makes their names unique.
RUN_ID=$(cat /proc/sys/kernel/random/uuid)
netns_run $NS1 $IP1 "$TMP/master_rt1.log" rosmaster --core -p 11311
netns_run $NS2 $IP2 "$TMP/master_rt2.log" rosmaster --core -p 11311
netns_run $NS1 $IP1 "$TMP/agent_rt1.log" $PY -m tractor_coop_systest.two_host_job agent rt1 "$TMP/events_rt1.jsonl"
netns_run $NS2 $IP2 "$TMP/agent_rt2.log" $PY -m tractor_coop_systest.two_host_job agent rt2 "$TMP/events_rt2.jsonl"
for id in rt1 rt2; do
  if [ $id = rt1 ]; then ns=$NS1; ip=$IP1; else ns=$NS2; ip=$IP2; fi
  mkdir -p "$TMP/$id"
  netns_run $ns $ip "$TMP/roslaunch_$id.log" roslaunch --wait --run_id "$RUN_ID" "$REPO/launch/sim_host_$id.launch" \
    scenario:="$REPO/config/scenarios/test_short_pair.yaml" out:="$TMP/$id" rate:="$RATE" \
    run_id:="job$$" lcm_url:="$URL" key_file:="$TMP/pair.key"
done
stage "started the masters, agents and hosts"
netns_wait_master $NS1 $IP1 30 || systest_setup_failed "ROS master in $NS1 did not come up within 30 s: $(tail -n 5 "$TMP/master_rt1.log" | tr '\n' ' ')"
netns_wait_master $NS2 $IP2 30 || systest_setup_failed "ROS master in $NS2 did not come up within 30 s: $(tail -n 5 "$TMP/master_rt2.log" | tr '\n' ' ')"
stage "both masters answer"
$PY -m tractor_coop_systest.two_host_job check --out "$OUT" --dir "$TMP" --ns1 $NS1 --ns2 $NS2 --veth1 $V1 --veth2 $V2 \
  --rate "$RATE" --job-tool "$JOB" --scenario "$TMP/rt2/scenario.yaml" &
NETNS_PIDS+=($!)
wait $!  # in the background so a SIGINT / SIGTERM runs the cleanup trap at once, not after the checker
rc=$?
echo "two_host_job_test: exit $rc after ${SECONDS} s (before cleanup)"
if [ $rc -ne 0 ]; then
  for f in roslaunch_rt1 roslaunch_rt2 agent_rt1 agent_rt2; do echo "---- $f.log (tail)"; tail -n 25 "$TMP/$f.log"; done
fi
exit $rc

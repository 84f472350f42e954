# Two "tractor computers" on one machine for the system tests (test/two_host_test.sh,
# test/two_host_job_test.sh): two network namespaces joined by a veth pair, with a multicast route
# on each end so LCM (udpm, ttl=1) crosses the veth. Needs root. Sourced, not executed.

# netns_teardown NS1 NS2 VETH1: kills whatever still runs in the namespaces, deletes them and the veth.
netns_teardown() {
  local ns
  for ns in "$1" "$2"; do
    for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null; done
    ip netns del "$ns" 2> /dev/null
  done
  ip link del "$3" 2> /dev/null
  return 0
}

# netns_setup NS1 NS2 VETH1 VETH2 IP1 IP2: removes leftovers of an earlier run, then makes the pair
# (IPs /24) with loopback up and 224.0.0.0/4 routed over the veth. Non-zero status on any failure.
netns_setup() {
  local ns1=$1 ns2=$2 v1=$3 v2=$4 ip1=$5 ip2=$6
  netns_teardown "$ns1" "$ns2" "$v1"
  ip netns add "$ns1" && ip netns add "$ns2" &&
    ip link add "$v1" type veth peer name "$v2" &&
    ip link set "$v1" netns "$ns1" && ip link set "$v2" netns "$ns2" &&
    ip -n "$ns1" addr add "$ip1/24" dev "$v1" && ip -n "$ns2" addr add "$ip2/24" dev "$v2" &&
    ip -n "$ns1" link set lo up && ip -n "$ns2" link set lo up &&
    ip -n "$ns1" link set "$v1" up && ip -n "$ns2" link set "$v2" up &&
    ip -n "$ns1" route add 224.0.0.0/4 dev "$v1" && ip -n "$ns2" route add 224.0.0.0/4 dev "$v2"
}

# netns_wait_master NS IP TIMEOUT_S: polls (every 0.1 s) until the ROS master at http://IP:11311 inside
# NS answers; non-zero status after TIMEOUT_S of wall time (each probe is a Python start, which takes
# seconds on a loaded machine, so the deadline is on the clock, not a count of probes).
netns_wait_master() {
  local deadline=$((SECONDS + $3))
  while [ $SECONDS -lt $deadline ]; do
    ip netns exec "$1" env ROS_MASTER_URI="http://$2:11311" ROS_IP="$2" ROS_HOSTNAME="$2" rosparam list > /dev/null 2>&1 && return 0
    sleep 0.1
  done
  return 1
}

# netns_run NS IP LOG CMD...: CMD in the background inside NS, output to LOG, with that host's ROS
# master (http://IP:11311) and a ROS_HOME and log directory of its own under $NETNS_TMP, as on two
# machines (two masters on port 11311 must not share roscore-11311.pid: a start-up race seen in CI);
# its pid is added to NETNS_PIDS.
NETNS_PIDS=()
netns_run() {
  local ns=$1 ip=$2 log=$3; shift 3
  ip netns exec "$ns" env ROS_MASTER_URI="http://$ip:11311" ROS_IP="$ip" ROS_HOSTNAME="$ip" \
    ROS_HOME="$NETNS_TMP/ros_$ns" ROS_LOG_DIR="$NETNS_TMP/ros_$ns/log" "$@" > "$log" 2>&1 &
  NETNS_PIDS+=($!)
}

# netns_stop_all: SIGINT to every NETNS_PIDS process, 5 s in all for them to exit (one deadline),
# then SIGKILL.
netns_stop_all() {
  local deadline=$((SECONDS + 5)) pid alive
  for pid in "${NETNS_PIDS[@]}"; do kill -INT "$pid" 2> /dev/null; done
  while [ $SECONDS -lt $deadline ]; do
    alive=0
    for pid in "${NETNS_PIDS[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for pid in "${NETNS_PIDS[@]}"; do kill -KILL "$pid" 2> /dev/null; done
  return 0
}

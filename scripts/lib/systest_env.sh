# Sourced by each system test under test/ (`test/<name>_test.sh <junit.xml>`, run by scripts/test):
# sets OUT (the JUnit file, absolute; default /tmp/<name>.xml), REPO, Debian's PATH first, the ROS
# environment (inherited from scripts/test, else $TCOOP_WS's or the repository's devel space) and
# scripts/lib on PYTHONPATH (fault_harness.py, check_util.py), the one-host ROS network (ROS_HOSTNAME
# 127.0.0.1, scripts/lib/sim_network.sh); systest_setup_failed.
# usage: source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" <name>
OUT=$(realpath -m "${1:-/tmp/$2.xml}")
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH
if ! rospack find tractor_coop_gnss > /dev/null 2>&1; then
  for ws in "${TCOOP_WS:-}" "$REPO/catkin_ws"; do
    [ -n "$ws" ] && [ -f "$ws/devel/setup.bash" ] && { set +u; source "$ws/devel/setup.bash"; set -u; break; }
  done
fi
export PYTHONPATH="$REPO/scripts/lib${PYTHONPATH:+:$PYTHONPATH}"
# shellcheck source=sim_network.sh
source "$REPO/scripts/lib/sim_network.sh"

# systest_setup_failed MESSAGE: for a test that cannot even start: $OUT with one failed case "setup"
# (fault_harness.Report), the message on stderr, exit 1.
SYSTEST_NAME=${2:-system_test}
systest_setup_failed() {
  /usr/bin/python3 -c 'import sys; from fault_harness import Report
r = Report(sys.argv[1], sys.argv[2]); r.check("setup", False, sys.argv[3]); r.write()' "$SYSTEST_NAME" "$OUT" "$1" > /dev/null
  echo "$SYSTEST_NAME: $1" >&2
  exit 1
}
# Simulations on 127.0.0.1 (no host name to resolve); a host where roslaunch cannot start fails here,
# with the cause, instead of with missing results.
sim_network_env 2> /dev/null || systest_setup_failed "$(sim_network_problem)"

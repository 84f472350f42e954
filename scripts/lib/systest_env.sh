# Sourced by each system test under test/ (`test/<name>_test.sh <junit.xml>`, run by scripts/test):
# sets OUT (the JUnit file, absolute; default /tmp/<name>.xml), REPO, Debian's PATH first, the ROS
# environment (inherited from scripts/test, else $TCOOP_WS's or the repository's devel space) and
# scripts/lib on PYTHONPATH (fault_harness.py).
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

#!/usr/bin/env bash
# The stop switch on the CAN bus (PGN 0xFD02 from a foreign source, docs/faults.md and docs/can.md)
# in the full two-tractor stack: a frame injected on RT2's loopback bus mid-pass stops both tractors
# (RT1 through the link), they stay stopped, a resume is refused while the switch says stop, the
# switch's release is no resume, the documented resume (on RT1) restarts both; then the job
# completes without collision, every swath once (scripts/lib/bus_estop_check.py).
# Usage: bus_estop_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" bus_estop_test
exec /usr/bin/python3 "$REPO/scripts/lib/bus_estop_check.py" "$OUT" "$REPO"

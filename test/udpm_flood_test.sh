#!/usr/bin/env bash
# The link's receive path under attack in the full two-tractor stack (launch/sim_pair.launch,
# test_short_pair job): the LC03 datagram that crashes liblcm's udpm receive path, then random and
# mutated datagrams at full rate to every link channel. link_client and the server must survive,
# the heartbeat age stay below half the watchdog time, the job complete with every swath covered
# once and no collision. The logic is scripts/lib/udpm_flood_check.py. Usage: udpm_flood_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" udpm_flood_test
exec /usr/bin/python3 "$REPO/scripts/lib/udpm_flood_check.py" "$OUT" "$REPO"

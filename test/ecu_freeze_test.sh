#!/usr/bin/env bash
# Fault test: RT1's navigator frozen (SIGSTOP) mid-pass in the two-tractor stack;
# the test is scripts/lib/tractor_coop_systest/ecu_freeze.py.
# Usage: ecu_freeze_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" ecu_freeze_test

exec /usr/bin/python3 -m tractor_coop_systest.ecu_freeze "$OUT"

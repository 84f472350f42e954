#!/usr/bin/env bash
# Every shipped launch file loads and names existing nodes and files;
# the test is scripts/lib/tractor_coop_systest/launch_check.py.
# Usage: launch_check_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" launch_check_test

exec /usr/bin/python3 -m tractor_coop_systest.launch_check "$OUT"

#!/usr/bin/env bash
# Fault test: a navigator killed (SIGKILL) mid-pass, respawned, resuming from its journal;
# the test is scripts/lib/tractor_coop_systest/navigator_kill_pair.py.
# Usage: navigator_kill_pair_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" navigator_kill_pair_test

exec /usr/bin/python3 -m tractor_coop_systest.navigator_kill_pair "$OUT"

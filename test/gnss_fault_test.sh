#!/usr/bin/env bash
# Fault test: GNSS fix lost and position jump on RT2 in the two-tractor stack;
# the test is scripts/lib/tractor_coop_systest/gnss_fault.py.
# Usage: gnss_fault_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" gnss_fault_test

exec /usr/bin/python3 -m tractor_coop_systest.gnss_fault "$OUT"

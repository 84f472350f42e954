#!/usr/bin/env bash
# Randomized scenario sweep of the batch simulator: at least 200 seeded variants (rows 10-1000 m,
# 2-24 swaths, 8-50 m spacing, both safety models, adjacent / skip 1 / skip 2, noise seeds 1-3),
# each refused at load with a message naming the key and value, or run to the end with no
# collision, no deadlock, the zone limit kept while both move and every swath worked once; E_w
# against the best single-tractor plan <= 100 %. Logic: scripts/lib/scenario_sweep.py.
# Usage: scenario_sweep_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" scenario_sweep_test
exec nice /usr/bin/python3 "$REPO/scripts/lib/scenario_sweep.py" "$OUT" --jobs 2

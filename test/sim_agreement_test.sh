#!/usr/bin/env bash
# The ROS graph is as reproducible as the batch simulator (docs/main_job.md): adjacent_rectangle and
# skip1 each run once through launch/sim_pair.launch (rate 0) and agree with tractor_coop_batch on the
# same scenario file and seed within 0.5 % on the total time and 2 s on every turn's wait of each
# tractor, with the same pass order, no collision and every swath once; adjacent_rectangle runs a
# second time and its metrics.json and timeseries.csv are byte-identical to the first run's
# (scripts/lib/sim_agreement.py). About 3 x 50-120 s wall. Usage: sim_agreement_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" sim_agreement_test
exec /usr/bin/python3 "$REPO/scripts/lib/sim_agreement.py" "$OUT" --scenario adjacent_rectangle --scenario skip1 \
  --repeat adjacent_rectangle

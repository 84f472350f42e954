#!/usr/bin/env bash
# Config validation at start-up: the config table test and the nodes refusing bad parameters;
# the test is scripts/lib/tractor_coop_systest/config_validation.py.
# Usage: config_validation_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" config_validation_test

exec /usr/bin/python3 -m tractor_coop_systest.config_validation "$OUT"

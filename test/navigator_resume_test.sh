#!/usr/bin/env bash
# Fault test: one navigator killed mid-pass and respawned resumes from its journal;
# the test is scripts/lib/tractor_coop_systest/navigator_resume.py.
# Usage: navigator_resume_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" navigator_resume_test

exec /usr/bin/python3 -m tractor_coop_systest.navigator_resume "$OUT"

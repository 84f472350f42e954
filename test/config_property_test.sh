#!/usr/bin/env bash
# Property test of the config readers (scripts/lib/config_property.py): every numeric key of the
# shipped scenario, field and tractor files, given 0, -1, 1e-300, 1e300, NaN, inf and each edge of
# its range +-1 % (ranges from tractor_coop_batch --print-ranges), must end refused with the key
# named (exit 2) or in a completed run without collision (exit 0); prints the counts per outcome.
# Usage: config_property_test.sh <junit.xml>
set -u
source "$(dirname "$0")/../scripts/lib/systest_env.sh" "${1:-}" config_property_test
exec nice /usr/bin/python3 "$REPO/scripts/lib/config_property.py" "$OUT" "$REPO"

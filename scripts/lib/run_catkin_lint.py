#!/usr/bin/env python3
"""Runs catkin_lint on the workspace and writes the outcome as a JUnit test case.

Errors fail the test; warnings are printed (each must be fixed or explained in the README).
"""
import json
import subprocess
import sys
from xml.sax.saxutils import escape


def main(src_dir: str, out_xml: str) -> int:
    proc = subprocess.run(
        ["catkin_lint", "-W2", "--offline", "--json", src_dir],
        capture_output=True, text=True)
    try:
        report = json.loads(proc.stdout)
    except json.JSONDecodeError:
        report = {"errors": [{"id": "CATKIN_LINT_CRASHED", "text": proc.stdout + proc.stderr,
                              "location": {}}], "warnings": []}
    errors = report.get("errors", [])
    warnings = report.get("warnings", [])

    def fmt(p):
        loc = p.get("location", {})
        return f"{loc.get('package', '?')}: {loc.get('file', '')}:{loc.get('line', '')}: {p['id']}: {p['text']}"

    for w in warnings:
        print("catkin_lint warning: " + fmt(w), file=sys.stderr)
    for e in errors:
        print("catkin_lint error: " + fmt(e), file=sys.stderr)
    body = ""
    if errors:
        body = '<failure message="catkin_lint errors">%s</failure>' % escape("\n".join(fmt(e) for e in errors))
    with open(out_xml, "w") as f:
        f.write('<?xml version="1.0"?>\n<testsuite name="catkin_lint" tests="1" failures="%d">'
                '<testcase classname="workspace" name="catkin_lint">%s</testcase></testsuite>\n'
                % (1 if errors else 0, body))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))

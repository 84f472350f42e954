#!/usr/bin/env python3
"""Counts JUnit/gtest result XML files under a directory and prints 'tests: N passed, M failed'.

A broken XML file, a missing result (listed in system/missing.txt) or a non-zero run_tests exit
(recorded in run_tests.rc) each count as one failure. Exits 1 when anything failed or nothing ran.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main(results_dir: pathlib.Path) -> int:
    passed, failed, skipped = 0, 0, 0
    failures = []
    for xml_file in sorted(results_dir.rglob("*.xml")):
        try:
            root = ET.parse(xml_file).getroot()
        except ET.ParseError as e:
            failed += 1
            failures.append(f"{xml_file}: broken result file ({e})")
            continue
        cases = list(root.iter("testcase"))
        if not cases and root.tag in ("testsuite", "testsuites"):
            # A suite that errored before running cases (e.g. rostest could not launch).
            errs = int(root.get("errors", "0")) + int(root.get("failures", "0"))
            if errs:
                failed += 1
                failures.append(f"{xml_file}: suite error without test cases")
            continue
        for case in cases:
            name = f"{case.get('classname', '?')}.{case.get('name', '?')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                failures.append(f"{xml_file.name}: {name}")
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    missing = results_dir / "system" / "missing.txt"
    if missing.exists():
        for line in missing.read_text().split():
            failed += 1
            failures.append(f"{line}: no result file")
    rc_file = results_dir.parent / "run_tests.rc"
    if rc_file.exists() and rc_file.read_text().strip() not in ("", "0"):
        failed += 1
        failures.append(f"catkin_make run_tests exited {rc_file.read_text().strip()}")
    for f in failures:
        print(f"FAILED {f}")
    if passed + failed == 0:
        print("no test ran")
    suffix = f", {skipped} skipped" if skipped else ""
    print(f"tests: {passed} passed, {failed} failed{suffix}")
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1])))

#!/usr/bin/python3
"""Counts gtest/rostest JUnit result files: one line per suite, then `tests: N passed, M failed`.

Exit status 1 when any test failed or errored, when a result file is unreadable, or when no test
ran at all.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def suites(root):
    return [root] if root.tag == "testsuite" else root.iter("testsuite")


def main(results_dir):
    passed = failed = 0
    files = sorted(pathlib.Path(results_dir).rglob("*.xml"))
    for f in files:
        try:
            root = ET.parse(f).getroot()
        except ET.ParseError as e:
            print(f"  {f.name}: unreadable result file ({e})")
            failed += 1
            continue
        for suite in suites(root):
            p = m = 0
            for case in suite.iter("testcase"):
                if case.find("skipped") is not None:
                    continue
                bad = case.find("failure") is not None or case.find("error") is not None
                m += bad
                p += not bad
                if bad:
                    print(f"  FAILED {suite.get('name')}.{case.get('name')}")
            # A suite-level error with no test cases (crash, missing result) counts as a failure.
            if p + m == 0 and int(suite.get("errors", 0) or 0) + int(suite.get("failures", 0) or 0):
                m = 1
            passed, failed = passed + p, failed + m
            status = "ok" if m == 0 else "FAILED"
            print(f"{status:6} {f.parent.name}/{f.name} [{suite.get('name')}]: {p} passed, {m} failed")
    print(f"tests: {passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))

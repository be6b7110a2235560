#!/usr/bin/env python3
"""Count JUnit test cases under the given folders: prints "N passed, N failed[, N skipped]".

catkin_test_results gives the verdict; this gives the count of test cases, since it adds up a
gtest file's <testsuites> and <testsuite> totals twice. A rostest contributes its wrapper case
(did the test node run and report) and the cases of the test node.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def main(args):
    extra_failed = 0
    if args[:1] == ["--extra-failed"]:
        extra_failed, args = int(args[1]), args[2:]
    folders = args or ["build"]
    passed = skipped = 0
    failed = extra_failed
    failures = []
    for folder in folders:
        for path in sorted(Path(folder).rglob("*.xml")):
            if "test_results" not in path.parts and "lint_results" not in path.parts:
                continue
            try:
                root = ET.parse(path).getroot()
            except ET.ParseError:
                print(f"unreadable result file: {path}", file=sys.stderr)
                failed += 1
                continue
            if root.tag not in ("testsuite", "testsuites"):
                continue
            for case in root.iter("testcase"):
                problem = case.find("failure")
                if problem is None:
                    problem = case.find("error")
                if problem is not None:
                    failed += 1
                    failures.append((path, case, problem))
                elif case.find("skipped") is not None or case.get("status") == "notrun":
                    skipped += 1
                else:
                    passed += 1
    # The failing cases, with the start of their message, so a CI log tail shows what broke.
    for path, case, problem in failures:
        text = (problem.get("message") or "") + "\n" + (problem.text or "")
        lines = [ln for ln in text.strip().splitlines() if ln.strip()][:12]
        print(f"FAILED {case.get('classname', '')}.{case.get('name', '')} ({path})")
        for ln in lines:
            print(f"    {ln[:200]}")
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

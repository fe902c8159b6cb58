#!/usr/bin/env python3
"""Counts the JUnit results catkin's run_tests wrote and prints one closing line:
"N passed, N failed, N skipped". Exits 1 when any test failed, errored, or when no test ran.

catkin's run_tests exits 0 even when tests fail, so `make test` decides by this script.
A result file that cannot be parsed counts as one failure (a crashed test may leave one half written).
"""
import pathlib
import sys
import xml.etree.ElementTree as ElementTree


def count_file(path):
    """Returns (passed, failed, skipped, failed_names) for one JUnit file."""
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as error:
        return 0, 1, 0, ["%s (unreadable: %s)" % (path.name, error)]
    passed = failed = skipped = 0
    failed_names = []
    for case in root.iter("testcase"):
        name = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
        if case.find("failure") is not None or case.find("error") is not None:
            failed += 1
            failed_names.append(name)
        elif case.find("skipped") is not None or case.get("status") == "notrun":
            skipped += 1
        else:
            passed += 1
    # A suite that reports errors or failures without listing test cases still failed.
    if passed + failed + skipped == 0:
        reported = int(root.get("errors", "0") or 0) + int(root.get("failures", "0") or 0)
        if reported > 0:
            failed += reported
            failed_names.append("%s (suite-level failure)" % path.name)
    return passed, failed, skipped, failed_names


def main(argv):
    if len(argv) != 2:
        print("usage: summarize_test_results.py TEST_RESULTS_DIR", file=sys.stderr)
        return 2
    results_dir = pathlib.Path(argv[1])
    files = sorted(results_dir.rglob("*.xml")) if results_dir.is_dir() else []
    # rostest writes a wrapper file (rostest-*.xml) beside the inner test's own results
    # (rosunit-*.xml); counting both would count each test twice, so wrappers count only when the
    # inner results are missing (the test node crashed or never started).
    inner_present = any(f.name.startswith("rosunit-") for f in files)
    total_passed = total_failed = total_skipped = 0
    failures = []
    for path in files:
        if path.name.startswith("rostest-") and inner_present:
            passed, failed, skipped, names = count_file(path)
            # Keep the wrapper's failures (e.g. a test node that never reported), not its passes.
            total_failed += failed
            failures += names
            continue
        passed, failed, skipped, names = count_file(path)
        total_passed += passed
        total_failed += failed
        total_skipped += skipped
        failures += names
    for name in failures:
        print("FAILED: %s" % name)
    if total_passed + total_failed == 0:
        print("no test results found under %s" % results_dir)
        total_failed = max(total_failed, 1)
    print("%d passed, %d failed, %d skipped" % (total_passed, total_failed, total_skipped))
    return 0 if total_failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))

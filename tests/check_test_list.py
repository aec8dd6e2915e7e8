"""ctest check: every ctest entry of a build tree has a name of its own and a timeout.

Two entries with one name (two GoogleTest files defining the same Suite.Test) make a failure
report ambiguous; an entry without a TIMEOUT property waits out a hang for ctest's default of
1e7 s ("Test timeout computed to be: 10000000" with enable_testing() alone, as here; the 1500 s
default comes only with include(CTest)).
Lists the tree's tests with `ctest --show-only=json-v1` and fails naming every offender.
    check_test_list.py CTEST BUILD_DIR
"""
import collections
import json
import subprocess
import sys


def problems(tests):
    """The complaints about @p tests (ctest's json-v1 "tests" list), empty when all is well."""
    found = []
    counts = collections.Counter(test["name"] for test in tests)
    for name, count in sorted(counts.items()):
        if count > 1:
            found.append("%d ctest entries are named %r" % (count, name))
    for test in tests:
        timeouts = [p["value"] for p in test.get("properties", []) if p["name"] == "TIMEOUT"]
        if not timeouts or not float(timeouts[0]) > 0:
            found.append("%r has no TIMEOUT property" % test["name"])
    return found


def self_test():
    """The check itself must be able to fail: a duplicate and a missing timeout are reported."""
    timed = [{"name": "TIMEOUT", "value": 60}]
    sample = [{"name": "A.x", "properties": timed}, {"name": "A.x", "properties": timed},
              {"name": "B.y", "properties": []}, {"name": "C.z", "properties": timed}]
    got = problems(sample)
    expected = ["2 ctest entries are named 'A.x'", "'B.y' has no TIMEOUT property"]
    if got != expected:
        print("check_test_list: FAIL: the self-test found %s, expected %s" % (got, expected))
        sys.exit(1)


def main():
    ctest, build_dir = sys.argv[1], sys.argv[2]
    self_test()
    listing = subprocess.run([ctest, "--show-only=json-v1", "--test-dir", build_dir], check=True,
                             stdout=subprocess.PIPE, text=True).stdout
    tests = json.loads(listing)["tests"]
    found = problems(tests)
    for complaint in found:
        print("check_test_list: FAIL: " + complaint)
    if found:
        sys.exit(1)
    print("check_test_list: OK (%d ctest entries, names unique, each with a timeout)" % len(tests))


main()

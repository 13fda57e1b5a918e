#!/usr/bin/env python3
"""Every test docs/safety.md names exists (#16, the traceability table).

Reads the back-quoted test names of docs/safety.md: `Suite.Name` (exact), `Suite.Prefix…` or
`Suite.Prefix*` (a prefix), `Suite.*` (the suite), `…Part` or `…Part…` (a test of the suite
named last on the same line whose name contains Part), and Qt Test's `Class::function`. Lists the
tests of every test executable under the build tree: GoogleTest's (--gtest_list_tests) and Qt
Test's (-datatags, offscreen), and fails, naming each one, when a named test matches none.
Usage: check-safety-traceability.py DOCS_SAFETY_MD BUILD_DIR
"""
import os
import re
import subprocess
import sys

# Qt Test's classes end in "Test" (MainWindowTest::name); other `A::b` are C++ names, not tests.
NAME = re.compile(r"`([A-Z][a-z][A-Za-z0-9]*)\.([A-Za-z0-9]+[…*]?|\*)`|`…([A-Za-z0-9]+)…?`"
                  r"|`([A-Z][A-Za-z0-9]*Test)::([A-Za-z0-9]+)`")
QT_ENV = dict(os.environ, QT_QPA_PLATFORM="offscreen")


def qt_tests(path):
    """A Qt Test executable's functions as (class, function): -datatags prints
    "namespace::Class function [tag]" per function; a GoogleTest one prints nothing of the kind."""
    try:
        out = subprocess.run([path, "-datatags"], capture_output=True, text=True, timeout=60,
                             env=QT_ENV).stdout
    except (OSError, subprocess.TimeoutExpired):
        return set()
    found = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and "::" in parts[0] and re.fullmatch(r"[A-Za-z0-9_]+", parts[1]):
            found.add((parts[0].split("::")[-1], parts[1]))
    return found


def listed_tests(build_dir):
    tests = set()
    for root, _dirs, files in os.walk(build_dir):
        if "CMakeFiles" in root or "_autogen" in root:
            continue
        for f in files:
            path = os.path.join(root, f)
            if not f.endswith("_test") or not os.access(path, os.X_OK):
                continue
            try:
                out = subprocess.run([path, "--gtest_list_tests"], capture_output=True, text=True,
                                     timeout=60).stdout
            except (OSError, subprocess.TimeoutExpired):
                continue
            if "[==========]" not in out and not any(l.endswith(".") for l in out.splitlines()):
                tests |= qt_tests(path)
                continue
            suite = None
            for line in out.splitlines():
                if not line.strip():
                    continue
                if not line.startswith(" ") and line.rstrip().endswith("."):
                    suite = line.strip()[:-1]
                elif line.startswith("  ") and suite:
                    tests.add((suite, line.split("#")[0].strip()))
    return tests


def matches(tests, suite, pattern, contains=False):
    for s, name in tests:
        if s != suite:
            continue
        if pattern == "*" or (contains and pattern in name) or (not contains and name == pattern):
            return True
        if not contains and pattern[-1:] in ("…", "*") and name.startswith(pattern[:-1]):
            return True
    return False


def main():
    docs, build_dir = sys.argv[1], sys.argv[2]
    tests = listed_tests(build_dir)
    if len(tests) < 100:
        print(f"only {len(tests)} tests found under {build_dir}: build the tests first")
        return 1
    missing, named = [], 0
    with open(docs, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            suite = None
            for m in NAME.finditer(line):
                if m.group(1):
                    suite, pattern, contains = m.group(1), m.group(2), False
                elif m.group(4):
                    suite, pattern, contains = m.group(4), m.group(5), False
                elif suite:
                    pattern, contains = m.group(3), True
                else:
                    continue
                named += 1
                if not matches(tests, suite, pattern, contains):
                    missing.append(f"docs/safety.md:{number}: {suite}.{pattern}")
    for m in missing:
        print(f"no such test: {m}")
    print(f"{named} test names in {docs}, {len(missing)} missing, {len(tests)} tests listed")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())

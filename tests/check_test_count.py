#!/usr/bin/env python3
"""Checks that ctest ran every test the test binaries hold.

Usage: check_test_count.py [--spec=SPEC] JUNIT.xml BUILD_DIR MODULE [MODULE ...]

JUNIT.xml is ctest's --output-junit report of the run. For every MODULE, the binary
BUILD_DIR/tests/test_MODULE is asked for its own list of tests (--list-test-names-only), which no
discovery filter touches, and the run must hold a test "MODULE/<name>" for each of them. Prints the
counts (run, skipped, failed) and every skipped test; exits 1 when a test of a binary did not run.
--spec=SPEC: the Catch2 test spec the tests were registered with (the sanitized build: "~[release]"); the
binaries are asked for the tests it selects, and the ones it leaves out are counted and named as such.
"""
import subprocess
import sys
import xml.etree.ElementTree as ET


def binary_tests(build_dir, module, spec=None):
    exe = f"{build_dir}/tests/test_{module}"
    out = subprocess.run([exe] + ([spec] if spec else []) + ["--list-test-names-only"], capture_output=True,
                         text=True)
    names = [line.rstrip("\n") for line in out.stdout.splitlines() if line.strip()]
    # Catch2 quotes names that start with '#'
    return {n[1:-1] if n.startswith('"#') and n.endswith('"') else n for n in names}


def main():
    args = sys.argv[1:]
    spec = None
    if args and args[0].startswith("--spec="):
        spec = args.pop(0)[len("--spec="):] or None
    if len(args) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    junit, build_dir, modules = args[0], args[1], args[2:]
    cases = ET.parse(junit).getroot().iter("testcase")
    ran, skipped, failed = {}, [], []
    for case in cases:
        name = case.get("name")
        ran[name] = case
        if case.find("skipped") is not None or case.get("status") in ("notrun", "disabled"):
            skipped.append(name)
        elif case.find("failure") is not None or case.get("status") == "fail":
            failed.append(name)
    ok = True
    held_total = 0
    left_out = []
    for module in modules:
        held = binary_tests(build_dir, module, spec)
        held_total += len(held)
        if spec:
            left_out += sorted(f"{module}/{n}" for n in binary_tests(build_dir, module) - held)
        missing = sorted(n for n in held if f"{module}/{n}" not in ran)
        for n in sorted(held):
            if ";" in n:  # CMake splits lists on ';': catch_discover_tests registers such a test as two
                print(f"test_{module}: the name {n!r} holds a ';', which ctest cannot register", file=sys.stderr)
        if not held:
            print(f"test_{module}: holds no tests", file=sys.stderr)
            ok = False
        if missing:
            ok = False
            print(f"test_{module}: {len(missing)} of its {len(held)} tests did not run:", file=sys.stderr)
            for n in missing[:20]:
                print(f"  {n}", file=sys.stderr)
    print(f"  ctest ran {len(ran)} tests ({held_total} held by the {len(modules)} test binaries): "
          f"{len(ran) - len(skipped) - len(failed)} passed, {len(skipped)} skipped, {len(failed)} failed")
    for n in skipped:
        print(f"  skipped: {n}")
    if left_out:
        print(f"  left to the Release suite by the spec {spec}: {len(left_out)} tests")
        for n in left_out:
            print(f"    {n}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

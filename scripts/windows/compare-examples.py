#!/usr/bin/env python3
"""Compare the Windows build's outputs with the Linux build's (issue 16).

For every examples/*.toml (and, once, a pipe whose reader quits early): `crash run EX --json` (numbers equal to 1e-12
relative, or 1e-12 absolute in the case's units for values that are
rounding noise about 0, such as a stopped vehicle's impact speed: the two
C libraries' sines differ in the last bit; 1e-9 for the simulation pairs,
which come through a finite-difference Jacobian; everything
else exactly), `crash run EX` and `crash compare EX`
(text byte for byte, apart from line endings), and the exit codes. The
Windows executable runs under Wine through scripts/windows/wine-runner.sh.

usage: compare-examples.py LINUX_CRASH WINDOWS_CRASH_EXE
"""
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
RUNNER = ROOT / "scripts" / "windows" / "wine-runner.sh"
TOLERANCE = 1e-12
# The simulation pairs pass the survey through the inverse's
# finite-difference Jacobian (relative step 1e-4), which turns the two C
# libraries' last-bit differences (1e-16) into about 1e-11.
FINITE_DIFFERENCE_PART = ".simulation_pairs["
FINITE_DIFFERENCE_TOLERANCE = 1e-9


def run(cmd):
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True)
    return p.returncode, p.stdout.decode("utf-8").replace("\r\n", "\n")


def same(a, b, path):
    """The first difference between two JSON values, or None."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return None if a == b else f"{path}: {a!r} != {b!r}"
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        tol = FINITE_DIFFERENCE_TOLERANCE if FINITE_DIFFERENCE_PART in path else TOLERANCE
        if a == b or math.isclose(a, b, rel_tol=tol, abs_tol=tol):
            return None
        return f"{path}: {a!r} != {b!r}"
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return f"{path}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            d = same(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{path}: {len(a)} items != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = same(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"


def main():
    linux, windows = sys.argv[1], sys.argv[2]
    failures, checks = [], 0
    for ex in sorted((ROOT / "examples").glob("*.toml")):
        rel = str(ex.relative_to(ROOT))
        for args in (["run", rel, "--json"], ["run", rel], ["compare", rel]):
            checks += 1
            lc, lo = run([linux, *args])
            wc, wo = run([str(RUNNER), windows, *args])
            what = " ".join(args)
            if lc != wc:
                failures.append(f"{what}: exit {lc} on Linux, {wc} on Windows")
            elif "--json" in args:
                d = same(json.loads(lo), json.loads(wo), "$")
                if d:
                    failures.append(f"{what}: {d}")
            elif lo != wo:
                failures.append(f"{what}: the text differs")
    # A reader that quits early (`crash.exe compare … | head`): on Windows
    # the write then fails with ERROR_PIPE_NOT_CONNECTED, which must be
    # as quiet as Linux's EPIPE (issue 16).
    for name, cmd in (("Linux", [linux]), ("Windows", [str(RUNNER), windows])):
        checks += 1
        p = subprocess.Popen(
            [*cmd, "compare", "examples/intersection.toml"],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        )
        p.stdout.read(64)
        p.stdout.close()
        err = p.stderr.read().decode("utf-8", "replace")
        code = p.wait()
        if code != 0 or "cannot write" in err:
            failures.append(f"{name}: output into a pipe closed early: exit {code}, {err.strip()!r}")
    for f in failures:
        print("DIFFERENT", f)
    print(f"{checks - len(failures)} of {checks} outputs the same on Windows (Wine) as on Linux")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Compare the x86-64-v3 build's outputs with the portable build's (issue 10).

A release ships both (crates/crash-cli/src/build.rs); the portable one
hands over to the other at start, so they must give the same results.
Both run on this machine with the same C library, so everything is
compared byte for byte: for every examples/*.toml `crash run --json`,
`crash compare`, `crash sensitivity --json` and `crash simulate --json`
(stdout and exit status), `crash mc --json` (every output, the default
outputs, and those without the model error) for two seeds on one and two
threads (without the timing lines), and `crash batch` of the
example CSV. Then the hand-over itself: the two binaries copied into one
folder, the portable one run by its own name must report the x86-64-v3
build (`--version`) and give the same Monte Carlo report.

usage: compare-builds.py PORTABLE_CRASH X86_64_V3_CRASH
"""
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
TIMING = (b'"elapsed', b'"samples_per_second')


def run(binary, args, env=None):
    """(exit status, stdout) of one command, with CRASH_BUILD=portable
    unless env says otherwise (so that each binary runs itself)."""
    environment = {"PATH": "/usr/bin:/bin", "CRASH_BUILD": "portable"}
    environment.update(env or {})
    p = subprocess.run([str(binary), *args], cwd=ROOT, capture_output=True, env=environment)
    out = b"\n".join(line for line in p.stdout.split(b"\n") if not line.strip().startswith(TIMING))
    return p.returncode, out


def main():
    portable, v3 = (pathlib.Path(a).resolve() for a in sys.argv[1:3])
    checks = []
    for ex in sorted((ROOT / "examples").glob("*.toml")):
        name = f"examples/{ex.name}"
        checks += [
            ["run", name, "--json"],
            ["compare", name],
            ["sensitivity", name, "--json"],
            ["simulate", name, "--json"],
        ]
    # Every output (the results written), the default outputs (in the
    # x86-64-v3 build straight from the kernel's lanes to the statistics),
    # and the default outputs without the model error.
    for seed in ["1", "7"]:
        for threads in ["1", "2"]:
            for outputs in [["--all"], [], ["--inputs-only"]]:
                checks.append(
                    ["mc", "examples/uncertain-intersection.toml", "--samples", "100003",
                     *outputs, "--json", "--seed", seed, "--threads", threads]
                )
    differ = 0
    with tempfile.TemporaryDirectory() as tmp:
        for args in checks:
            a, b = run(portable, args), run(v3, args)
            if a != b:
                differ += 1
                print(f"DIFFER: crash {' '.join(args)} (exit {a[0]} against {b[0]})")
        outs = []
        for binary, tag in [(portable, "portable"), (v3, "v3")]:
            out = pathlib.Path(tmp) / f"batch-{tag}.csv"
            status, _ = run(binary, ["batch", "examples/batch-damage-only.csv", "-o", str(out)])
            outs.append((status, out.read_bytes() if out.exists() else b""))
        checks.append(["batch"])
        if outs[0] != outs[1]:
            differ += 1
            print("DIFFER: crash batch examples/batch-damage-only.csv")

        # The hand-over: both binaries in one folder under their release names.
        folder = pathlib.Path(tmp) / "release"
        folder.mkdir()
        shutil.copy(portable, folder / "crash")
        shutil.copy(v3, folder / "crash-x86-64-v3")
        _, version = run(folder / "crash", ["--version"], env={"CRASH_BUILD": ""})
        if b"(x86-64-v3 build)" not in version:
            differ += 1
            print(f"DIFFER: the portable build did not hand over: --version gave {version!r}")
        mc = ["mc", "examples/uncertain-intersection.toml", "--samples", "20000", "--all", "--json"]
        if run(folder / "crash", mc, env={"CRASH_BUILD": ""}) != run(portable, mc):
            differ += 1
            print("DIFFER: crash mc through the hand-over")
        checks.append(["hand-over"])
    print(f"{len(checks) - differ}/{len(checks)} outputs the same in both builds")
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()

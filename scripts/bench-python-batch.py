#!/usr/bin/env python3
"""Benchmark: crash_revisited.batch against `crash batch` on the same rows.

Generates ROWS damage-only NHTSA-style rows (crates/crash-py/tests/rows.py:
every face, 2/4/6 crush points, A/B, class and NHTSA-vehicle stiffness),
writes them as a CSV file, then times

  1. `crash batch rows.csv -o out.csv` (the release binary: read, compute,
     write, sync, rename), wall clock;
  2. crash_revisited.batch(df) on the DataFrame pandas reads from that file
     (DataFrame in, DataFrame out; pandas' read_csv timed apart);
  3. the same with digits=6 (each result the double of crash batch's text);
  4. crash_revisited.batch(columns) on a dict of numpy arrays (no pandas
     frame in; still a DataFrame out when pandas is installed);

each one a wall-clock time of the whole call, and the CPU time of this
process during it (user + system, every thread: what the run costs on a
machine shared with others), and checks that the results agree (to the 6
significant digits crash batch writes). Not a test: the figures depend on
the machine and its load.

  python scripts/bench-python-batch.py [ROWS] [--threads N] [--crash PATH]

Needs crash_revisited, numpy and pandas installed, and the crash binary
(cargo build --release -p crash).
"""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
import pandas as pd

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "crates" / "crash-py" / "tests"))

import crash_revisited as cr  # noqa: E402
from rows import damage_only  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rows", nargs="?", type=int, default=1_000_000)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--crash", default=str(ROOT / "target" / "release" / "crash"))
    args = ap.parse_args()
    n = args.rows
    threads = ["--threads", str(args.threads)] if args.threads else []

    with tempfile.TemporaryDirectory(prefix="crash-bench-") as tmp:
        tmp = pathlib.Path(tmp)
        csv, out = tmp / "rows.csv", tmp / "out.csv"
        t = time.perf_counter()
        table = damage_only(n, seed=1)
        pd.DataFrame(table).to_csv(csv, index=False)
        print(f"{n} rows generated and written ({csv.stat().st_size / 1e6:.0f} MB) in {time.perf_counter() - t:.1f} s")

        t = time.perf_counter()
        before = os.times()
        p = subprocess.run([args.crash, "batch", str(csv), "-o", str(out), *threads], capture_output=True, text=True)
        cli = time.perf_counter() - t
        after = os.times()
        cli_cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
        if p.returncode != 0:
            sys.exit(p.stderr)
        print(f"crash batch (CSV file in, CSV file out, {out.stat().st_size / 1e6:.0f} MB):  "
              f"{cli:6.2f} s  {n / cli:10,.0f} rows/s   cpu {cli_cpu:6.2f} s")

        t = time.perf_counter()
        df = pd.read_csv(csv)
        read = time.perf_counter() - t
        print(f"pandas.read_csv of the same file (not counted below):      {read:6.2f} s")

        def timed(label, call):
            t, before = time.perf_counter(), os.times()
            result = call()
            wall, after = time.perf_counter() - t, os.times()
            cpu = (after.user - before.user) + (after.system - before.system)
            print(f"{label:<58}{wall:6.2f} s  {n / wall:10,.0f} rows/s   cpu {cpu:6.2f} s"
                  f"  ({wall / cli:.2f} x crash batch's time, {cpu / cli_cpu:.2f} x its cpu)")
            return result

        res = timed("crash_revisited.batch(DataFrame) -> DataFrame:", lambda: cr.batch(df, threads=args.threads))
        timed("crash_revisited.batch(DataFrame, digits=6) -> DataFrame:",
              lambda: cr.batch(df, threads=args.threads, digits=6))
        timed("crash_revisited.batch(dict of numpy arrays) -> DataFrame:", lambda: cr.batch(table, threads=args.threads))

        check = ["v1_delta_v_damage_mph", "v2_delta_v_damage_mph", "v1_crush_energy_ft_lb",
                 "restitution_damage", "closing_speed_at_centroid_damage_mph"]
        expected = pd.read_csv(out, usecols=check + ["error"], keep_default_na=False, dtype=str)
        for c in check:
            e = pd.to_numeric(expected[c].replace("", np.nan)).to_numpy(dtype=np.float64)
            np.testing.assert_allclose(res[c].to_numpy(), e, rtol=5e-6, atol=1e-8, equal_nan=True, err_msg=c)
        assert list(res["error"]) == list(expected["error"])
        failed = int((res["error"] != "").sum())
        print(f"results agree with crash batch's ({len(check)} columns and every error checked; "
              f"{n - failed} rows computed, {failed} failed); {os.cpu_count()} cores")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Instructions per steady-state firmware tick, counted by callgrind.

For each filter, runs tick_cost_driver under `valgrind --tool=callgrind` with
collection toggled on inside bins::Executive::tick(), once with N1 and once
with N2 ticks after the same warm-up; (I(N2) - I(N1)) / (N2 - N1) cancels
start-up and warm-up. Prints a Markdown table; exits 1 if the flight filter's
tick is over its budget (the issue's 3,000 instructions: the count is
deterministic for a given build, so the budget is the CI check itself) or a
driver run was not nominal.

What the count contains (everything executed inside Executive::tick()): the
sim clock's sleep to the deadline; reading the gyro frame from the sim CAN
bus and its decode (DLC, CRC, fields), sequence widening and the executive's
validation; the filter step; the visibility flags lookup and its background
service call; the encode of the four output frames (rate, sigma, status,
counters) and their hand-off to the CAN interface (the sim bus's send,
which stamps and queues each frame for the other port); mode, health and
counter bookkeeping. What it does not contain (the rig's work, outside
tick(), see tick_rig.hpp): the simulated sensor's sample (truth and error
model draws) and the encode of its frame before each tick, and the drain of
the published frames after it.

  /usr/bin/python3 tests/perf/tick_cost.py --driver build/host/tests/perf/bins_tick_cost_driver
"""
import argparse
import os
import re
import subprocess
import sys

FILTERS = ["paper", "flight", "flight-agnostic"]


def count(valgrind, driver, kind, n, out_dir):
    out = os.path.join(out_dir, f"callgrind.{kind}.{n}.out")
    cmd = [valgrind, "--tool=callgrind", "--toggle-collect=bins::Executive::tick()",
           f"--callgrind-out-file={out}", driver, kind, str(n)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout + r.stderr)
        raise SystemExit(f"driver failed ({kind}, N={n}): rc={r.returncode}")
    with open(out) as f:
        for line in f:
            m = re.match(r"^(summary|totals):\s+(\d+)", line)
            if m:
                return int(m.group(2)), r.stdout.strip()
    raise SystemExit(f"no totals in {out}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--driver", required=True)
    ap.add_argument("--valgrind", default="valgrind")
    ap.add_argument("--out", default="tick_cost")
    ap.add_argument("--n1", type=int, default=200)
    ap.add_argument("--n2", type=int, default=1200)
    ap.add_argument("--budget-flight", type=float, default=3000.0,
                    help="the issue's budget for the flight filter's tick; the run fails above it")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows, ok = [], True
    for kind in FILTERS:
        i1, s1 = count(a.valgrind, a.driver, kind, a.n1, a.out)
        i2, s2 = count(a.valgrind, a.driver, kind, a.n2, a.out)
        if not (0 < i1 < i2):
            # e.g. the toggled function was renamed: nothing counted must not pass as "met".
            raise SystemExit(f"callgrind counted nothing in Executive::tick() ({kind}: {i1}, {i2})")
        per = (i2 - i1) / (a.n2 - a.n1)
        budget = a.budget_flight if kind == "flight" else None
        verdict = "-" if budget is None else ("met" if per <= budget else "NOT MET")
        if budget is not None and per > budget:
            ok = False
            print(f"FAIL: {kind} tick {per:.1f} instructions > budget {budget:.0f}", file=sys.stderr)
        rows.append((kind, i1, i2, per, budget, verdict))
        print(f"# {s2}", file=sys.stderr)
    print(f"| filter | Ir (N={a.n1}) | Ir (N={a.n2}) | instructions / tick | budget | verdict |")
    print("|---|---:|---:|---:|---:|---|")
    for kind, i1, i2, per, budget, verdict in rows:
        b = "-" if budget is None else f"{budget:.0f}"
        print(f"| {kind} | {i1} | {i2} | {per:.1f} | {b} | {verdict} |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

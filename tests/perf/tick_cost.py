#!/usr/bin/python3
"""Instructions per steady-state firmware tick, counted by callgrind.

For each filter, runs tick_cost_driver under `valgrind --tool=callgrind` with
collection toggled on inside bins::Executive::tick(), once with N1 and once
with N2 ticks after the same warm-up; (I(N2) - I(N1)) / (N2 - N1) cancels
start-up and warm-up. Prints a Markdown table with the design goal's verdict
(3,000 instructions for the flight filter's tick) and exits 1 if the flight
tick is over its regression ceiling (--ceiling-flight: the count is
deterministic for a given build, so the ceiling is the CI check itself) or a
driver run was not nominal. The ceiling is the goal itself (CMakeLists.txt):
the flight tick meets it, about 1 % under (GCC 12, host preset; Clang 14
counted about 3 % more when last measured), and the table says "NOT MET" with the excess if a
change takes it over.

What the count contains (everything the firmware executes inside
Executive::tick(), the same driver bins-fw runs): the sleep to the deadline;
the capture window (checking for this period's frame, the bounded wait) and
the phase lock; reading the gyro frame and its decode (DLC, CRC, fields),
sequence widening and the executive's validation; the filter step; the
visibility flags lookup and its background service call; the encode of the
five output frames (rate, sigma, status, counters and the replay record
BinsTick; BinsStart once at start) and their hand-off to the CAN interface;
mode, health and counter bookkeeping.

Two figures per filter. "firmware" (the budgeted one) subtracts the
inclusive cost of the in-memory bus's entry points (SimCanBus::Port
receive/send/wait_readable, which also contain the simulated sensor putting
its frame on the bus): they stand in for the SocketCAN system calls and the
sensor, outside the firmware on the flight computer. "with sim bus" counts
the bus too (how the figure was reported before the capture window moved
into the executive). Neither
contains the rig's work outside tick() (tick_rig.hpp): the sensor's sample
(truth and error-model draws), the encode of its frame, the drain of the
published frames.

  /usr/bin/python3 tests/perf/tick_cost.py --driver build/host/bin/bins_tick_cost_driver
"""
import argparse
import os
import re
import subprocess
import sys

FILTERS = ["paper", "flight"]


# The in-memory bus's entry points (they do not call each other). The sensor's
# frames are emitted inside receive/wait_readable, so these cover it too.
BUS = ["bins::sim::SimCanBus::Port::receive(bins::hal::CanFrame&)",
       "bins::sim::SimCanBus::Port::send(bins::hal::CanFrame const&)",
       "bins::sim::SimCanBus::Port::wait_readable(long)"]


# The filter's step (reported on its own: what the tick's cost is made of).
STEP = {"paper": "bins::PaperFilter::step(bins::FilterInput const&)",
        "flight": "bins::FlightFilter::step(bins::FilterInput const&)"}


def count(valgrind, driver, kind, n, out_dir):
    """(all Ir inside Executive::tick(), Ir of the sim bus inside it, Ir of the filter step, driver stdout)."""
    out = os.path.join(out_dir, f"callgrind.{kind}.{n}.out")
    cmd = [valgrind, "--tool=callgrind", "--toggle-collect=bins::Executive::tick()",
           f"--callgrind-out-file={out}", driver, kind, str(n)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout + r.stderr)
        raise SystemExit(f"driver failed ({kind}, N={n}): rc={r.returncode}")
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", "--auto=no", out],
                         capture_output=True, text=True, check=True).stdout
    total, bus, step = None, {}, None
    for line in ann.splitlines():
        m = re.match(r"^\s*([\d,]+)\s+(\([^)]*\)\s+)?(.*)$", line)
        if not m:
            continue
        ir = int(m.group(1).replace(",", ""))
        if "PROGRAM TOTALS" in m.group(3):
            total = ir
        # "file:function [object]"; a function inlined from several files has
        # one line per file (no object), the largest is its inclusive cost.
        name = re.sub(r" \[[^]]*\]$", "", m.group(3).split(":", 1)[-1])
        for f in BUS:
            if name == f:
                bus[f] = max(bus.get(f, 0), ir)
        if name == STEP[kind]:
            step = max(step or 0, ir)
    if total is None:
        raise SystemExit(f"no totals in {out}")
    missing = [f for f in BUS if f not in bus]
    if missing:
        # a renamed bus function must not silently count as firmware (or as nothing)
        raise SystemExit(f"{kind}: bus function(s) not found in the profile: {missing}")
    if step is None:
        raise SystemExit(f"{kind}: filter step {STEP[kind]} not found in the profile")
    return total, sum(bus.values()), step, r.stdout.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--driver", required=True)
    ap.add_argument("--valgrind", default="valgrind")
    ap.add_argument("--out", default="tick_cost")
    ap.add_argument("--n1", type=int, default=200)
    ap.add_argument("--n2", type=int, default=1200)
    ap.add_argument("--budget-flight", type=float, default=3000.0,
                    help="the design goal for the flight filter's tick (reported: met / NOT MET)")
    ap.add_argument("--ceiling-flight", type=float, default=3000.0,
                    help="regression ceiling for the flight filter's tick; the run fails above it")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows, ok = [], True
    for kind in FILTERS:
        i1, b1, f1, _ = count(a.valgrind, a.driver, kind, a.n1, a.out)
        i2, b2, f2, s2 = count(a.valgrind, a.driver, kind, a.n2, a.out)
        if not (0 < i1 < i2) or not (0 < b1 < b2):
            # e.g. the toggled function was renamed: nothing counted must not pass as "met".
            raise SystemExit(f"callgrind counted nothing in Executive::tick() ({kind}: {i1}, {i2}; bus {b1}, {b2})")
        dn = a.n2 - a.n1
        per = {"with-bus": (i2 - i1) / dn, "firmware": ((i2 - b2) - (i1 - b1)) / dn, "step": (f2 - f1) / dn}
        budget = a.budget_flight if kind == "flight" else None
        verdict = "-"
        if budget is not None:
            over = per["firmware"] - budget
            verdict = "met" if over <= 0 else f"NOT MET (+{over:.0f})"
            if per["firmware"] > a.ceiling_flight:
                ok = False
                print(f"FAIL: {kind} tick {per['firmware']:.1f} instructions > regression ceiling "
                      f"{a.ceiling_flight:.0f}", file=sys.stderr)
        rows.append((kind, per, budget, verdict))
        print(f"# {s2}", file=sys.stderr)
    print("| filter | firmware instructions / tick | of which filter step | rest of the tick | with sim bus "
          "| goal | verdict |")
    print("|---|---:|---:|---:|---:|---:|---|")
    for kind, per, budget, verdict in rows:
        b = "-" if budget is None else f"{budget:.0f}"
        print(f"| {kind} | {per['firmware']:.1f} | {per['step']:.1f} | {per['firmware'] - per['step']:.1f} "
              f"| {per['with-bus']:.1f} | {b} | {verdict} |")
    print(f"\nregression ceiling (CI fails above it): flight {a.ceiling_flight:.0f}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

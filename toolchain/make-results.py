#!/usr/bin/python3
"""One results file from the outputs that exist: the main job's (out/) and the
test suite's reports (build/host). Stamped with the commit, the date and the
machine; each figure with the command that regenerates it. A source that is
absent, or older than the program it measures (rebuilt since), is listed as
"not run" without its numbers: never a stale figure.

  /usr/bin/python3 toolchain/make-results.py [--out out] [--build build/host] [--copy tests/RESULTS.md]

Called at the end of toolchain/run-main.sh. Writes OUT/RESULTS.md and the
committed copy (--copy; "" for none).
"""
import argparse
import datetime
import json
import os
import platform
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def git(*args):
    r = subprocess.run(["git", "-C", ROOT, *args], capture_output=True, text=True)
    return r.stdout.strip() if r.returncode == 0 else ""


def stamp(copy):
    # --dirty without the results copy itself (a previous run rewrote it).
    rev = git("describe", "--always") or "unknown"
    excl = [":(exclude)" + copy] if copy else []
    if git("status", "--porcelain", "--untracked-files=no", "--", ".", *excl):
        rev += "-dirty"
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return (f"Commit `{rev}` (`git describe --always --dirty`), generated {now} on {os.cpu_count()} CPUs "
            f"({cpu}), {platform.system()} {platform.release()}.")


class Results:
    def __init__(self, build):
        self.build = build
        self.parts = []
        self.not_run = []

    def fresh(self, path, program):
        """None if `path` is usable, else why not (absent, or older than `program`)."""
        if not os.path.exists(path):
            return "not run (no `%s`)" % os.path.relpath(path, ROOT)
        prog = os.path.join(self.build, program)
        if os.path.exists(prog) and os.path.getmtime(path) < os.path.getmtime(prog):
            return "not run since the last build (`%s` is older than `%s`)" % (
                os.path.relpath(path, ROOT), os.path.relpath(prog, ROOT))
        return None

    def section(self, title, command, paths, program, body):
        """body(paths) -> markdown lines; called only when every path is fresh."""
        why = next((w for w in (self.fresh(p, program) for p in paths) if w), None)
        out = ["## " + title, "", "Regenerate: `%s`" % command, ""]
        if command.startswith("ctest"):
            out[-2] += " (in the whole suite: `bash toolchain/run-tests.sh`)"
        if why:
            out.append("**%s**" % why)
            self.not_run.append(title)
        else:
            when = max(os.path.getmtime(p) for p in paths)
            out.append("Source: %s (%s)." % (", ".join("`%s`" % os.path.relpath(p, ROOT) for p in paths),
                                             datetime.datetime.fromtimestamp(when, datetime.timezone.utc)
                                             .strftime("%Y-%m-%d %H:%M UTC")))
            out += [""] + body(*paths)
        self.parts.append("\n".join(out) + "\n")


def text(path):
    with open(path) as f:
        return f.read().rstrip("\n")


def table_lines(path):
    return [l for l in text(path).splitlines()]


def paper(path):
    s = json.load(open(path))
    out = ["%d runs, seed %d; max |error| over the runs and the three axes, transients included." % (s["runs"], s["seed"]),
           "", "| stage | time, s | paper band, deg/s | max \\|error\\|, deg/s | vs band | NEES mean |",
           "|---|---|---:|---:|---:|---:|"]
    for st in s["stages"]:
        m = max(st["max_abs_error_dps"])
        out.append("| %d | %g-%g | %g | %.4f | %+.0f %% | %.3g |" % (st["stage"], st["t_start_s"], st["t_end_s"],
                                                                  st["paper_band_dps"], m, 100 * (m / st["paper_band_dps"] - 1),
                                                                  st["nees_mean"]))
    return out


def flight(path):
    s = json.load(open(path))
    f = s["flight"]
    out = ["%d runs, seed %d; whole flight (all samples from lift-off, all axes), deg/s." % (s["runs"], s["seed"]), "",
           "| RMS | p99 | max | NEES (3 dof) | NEES x/y/z | runs DEGRADED in flight | heap allocations after init |",
           "|---:|---:|---:|---:|---|---:|---:|",
           "| %.4f | %.4f | %.3f | %.3g | %s | %d | %d |" % (f["rms_dps"], f["p99_abs_error_dps"], f["max_abs_error_dps"],
                                                       f["nees_mean"], "/".join("%.2g" % x for x in f["nees_axis_mean"]),
                                                       s["runs_degraded_in_flight"], s["heap_allocations_after_init"]),
           "", "| stage | settled p99, worst axis | settled max, worst axis | NEES mean |", "|---|---:|---:|---:|"]
    for st in s["stages"]:
        out.append("| %d | %.4f | %.4f | %.3g |" % (st["stage"], max(st["settled_p99_abs_error_dps"]),
                                                  max(st["settled_max_abs_error_dps"]), st["nees_mean"]))
    return out


def matrix(md, txt):
    lines = table_lines(txt)
    verdict = [l for l in lines if l.startswith("acceptance:")]
    bad = [l for l in lines if l.startswith("FAIL")]
    dev = [l for l in lines if l.startswith("DEVIATION")]
    out = table_lines(md) + [""] + ["**%s**" % v for v in verdict]
    if bad:
        out += ["", "Failed:", ""] + ["- " + l for l in bad]
    if dev:
        out += ["", "Declared deviations (a looser, stated limit checked instead):", ""] + ["- " + l for l in dev]
    return out


def visibility(path):
    lines = table_lines(path)
    summary = [l.lstrip("# ") for l in lines if l.startswith("#")]
    rows = [l.split() for l in lines[1:] if l and not l.startswith("#")]
    per = {}
    for r in rows:
        per[r[1]] = per.get(r[1], 0) + 1
    return ["; ".join(summary) + ".", "",
            "Windows per station: " + ", ".join("%s %d" % kv for kv in sorted(per.items())) + "."]


def hil(rep, metrics):
    r = json.load(open(rep))
    failed = [c for c in r["checks"] if not c["pass"]]
    md = os.path.join(os.path.dirname(rep), "report.md")
    head = [l for l in table_lines(md)[:8] if l and not l.startswith("|")] if os.path.exists(md) else []
    head = [("**%s**" % l.lstrip("# ")) if l.startswith("#") else l for l in head]
    out = [x for l in head for x in (l, "")] + ["", "%d checks, %d failed%s." % (len(r["checks"]), len(failed),
                                                   (": " + ", ".join("`%s` %s %s %s" % (c["name"], c["figure"], c["relation"], c["limit"])
                                                                     for c in failed)) if failed else "")]
    keep = ("cadence.period_p99_ms", "latency.p99_ms", "latency.max_ms", "accuracy.sigma_coverage", "liftoff.latency_ms")
    out += ["", "| check | figure | limit | what |", "|---|---:|---|---|"]
    for c in r["checks"]:
        if c["name"] in keep or c["name"].startswith("visibility."):
            out.append("| %s | %s %s | %s %s | %s |" % (c["name"], c["figure"], c["unit"], c["relation"], c["limit"], c["what"]))
    out += ["", "Flight computer metrics (`metrics.txt`):", "", "```"] + table_lines(metrics) + ["```"]
    return out


def fenced_table(path):
    return ["```"] + table_lines(path) + ["```"]


def verbatim(path):
    return table_lines(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "out"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build/host"))
    ap.add_argument("--copy", default="tests/RESULTS.md", help="committed copy, relative to the tree ('' for none)")
    a = ap.parse_args()
    o, b = a.out, a.build
    vc = os.path.join(b, "tests/system/vcan")
    R = Results(b)
    R.section("Paper reproduction (the paper's filter, truth and gyro)",
              "build/host/bin/bins-sim --filter paper --runs 200 --seed 1 --out out/paper",
              [os.path.join(o, "paper/summary.json")], "bin/bins-sim", paper)
    R.section("Flight filter on the paper's truth with the paper's sensor keys",
              "build/host/bin/bins-sim --filter flight --runs 200 --seed 1 --config "
              "firmware/config/sensor-paper2012.toml --out out/flight-paper-sensor",
              [os.path.join(o, "flight-paper-sensor/summary.json")], "bin/bins-sim", flight)
    R.section("Estimation acceptance matrix (every truth profile, both filters, vs the hindsight oracle)",
              "/usr/bin/python3 tests/sim_hal/app/acceptance.py --sim build/host/bin/bins-sim --oracle build/host/bin/bins-oracle "
              "--work out/matrix --runs 200 --jobs 2 --plots",
              [os.path.join(o, "matrix/matrix.md"), os.path.join(o, "matrix/acceptance.txt")], "bin/bins-sim", matrix)
    R.section("Visibility schedule of the shipped example (24 h from the TLE epoch)",
              "build/host/bin/bins-visibility --config firmware/config/default.toml --start 2026-12-17T00:00:00Z "
              "--duration-h 24 --format table",
              [os.path.join(o, "visibility/windows-24h.txt")], "bin/bins-visibility", visibility)
    R.section("Tick cost (callgrind instructions per steady-state tick)",
              "ctest --test-dir build/host -R perf.tick_cost_callgrind",
              [os.path.join(b, "tests/perf/tick_cost/report.md")], "bin/bins_tick_cost_driver", verbatim)
    R.section("Footprint and loop stack",
              "ctest --test-dir build/host -R perf.footprint_report",
              [os.path.join(b, "tests/perf/footprint.md")], "bin/bins-fw", verbatim)
    R.section("Loop timing against the platform (vcan in UML, beside cyclictest)",
              "ctest --test-dir build/host -R vcan.latency_vs_cyclictest",
              [os.path.join(vc, "latency/report.md")], "bin/bins-fw", verbatim)
    for scn in ("nominal", "faults", "flood", "qemu"):
        R.section("vcan end-to-end: %s" % scn,
                  "ctest --test-dir build/host -R vcan.e2e_%s" % ("qemu_aarch64" if scn == "qemu" else scn),
                  [os.path.join(vc, "e2e", scn, "report.txt")], "bin/bins-fw",
                  fenced_table)
    R.section("Fault campaign (vcan, one UML boot)",
              "ctest --test-dir build/host -R vcan.fault_campaign",
              [os.path.join(vc, "fault_campaign/fault_campaign.md")], "bin/bins-fw", verbatim)
    R.section("Soak (vcan)",
              "ctest --test-dir build/host -L soak (600 s; longer: tests/README.md, \"Soak\")",
              [os.path.join(vc, "soak/report.txt")], "bin/bins-fw",
              fenced_table)
    R.section("HIL: systemd image on the emulated flight computer (start-up, watchdog, restarts)",
              "ctest --test-dir build/host -R 'hil\\.systemd'",
              [os.path.join(b, "vm-run/systemd/systemd-report.md")], "cross/aarch64-linux-gnu/bin/bins-fw", verbatim)
    R.section("HIL: bins-bench against the emulated ARM64 flight computer",
              "ctest --test-dir build/host -R hil.bench",
              [os.path.join(b, "vm-run/hil/report.json"), os.path.join(b, "vm-run/hil/metrics.txt")],
              "cross/aarch64-linux-gnu/bin/bins-fw", hil)

    head = ["# Results", "",
            "Generated by `toolchain/make-results.py` (the end of `bash toolchain/run-main.sh`) from the outputs "
            "present; do not edit by hand. " + stamp(a.copy), "",
            "A section is \"not run\" when its output is absent or older than the program it measures: "
            "its numbers are left out rather than shown stale. Not run here: %s." %
            (", ".join(R.not_run) if R.not_run else "none"), ""]
    doc = "\n".join(head) + "\n" + "\n".join(R.parts)
    os.makedirs(o, exist_ok=True)
    targets = [os.path.join(o, "RESULTS.md")] + ([os.path.join(ROOT, a.copy)] if a.copy else [])
    for t in targets:
        with open(t, "w") as f:
            f.write(doc)
    print("results: " + ", ".join(os.path.relpath(t, ROOT) for t in targets) +
          ("; not run: " + ", ".join(R.not_run) if R.not_run else ""))


if __name__ == "__main__":
    main()

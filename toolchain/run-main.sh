#!/usr/bin/env bash
# The main job: set up (Debian 12, root), build, then
#  1. the paper reproduction: bins-sim on the paper's truth (Table 1
#     programme, Table 2 gyro) with the paper filter, and with the flight
#     filter given the paper's sensor keys (RUNS Monte-Carlo runs each);
#  2. the estimation matrix: every truth profile of sim_hal with a realistic
#     gyro, both filters beside the hindsight oracle, RUNS runs per profile,
#     the targets checked (tests/sim_hal/app/acceptance.py), a plot per profile;
#  3. the ground-station visibility schedule of the shipped config's example;
#  4. out/RESULTS.md (and tests/RESULTS.md): every figure, stamped
#     (toolchain/make-results.py).
# Usage: bash toolchain/run-main.sh [RUNS]   (default 200)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-200}
bash toolchain/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host -j"$(nproc)"
BIN=build/host/bin
mkdir -p out/matrix
echo "== paper reproduction: bins-sim --filter paper --runs $RUNS (the paper's truth and gyro)"
"$BIN/bins-sim" --filter paper --runs "$RUNS" --seed 1 --out out/paper
echo "== the same truth, the flight filter with the paper's sensor keys (firmware/config/sensor-paper2012.toml)"
"$BIN/bins-sim" --filter flight --runs "$RUNS" --seed 1 --config firmware/config/sensor-paper2012.toml \
  --out out/flight-paper-sensor

echo
echo "== estimation matrix: truth profile x filter vs the hindsight oracle, $RUNS runs per profile"
set +e
/usr/bin/python3 tests/sim_hal/app/acceptance.py --sim "$BIN/bins-sim" --oracle "$BIN/bins-oracle" \
  --work out/matrix --runs "$RUNS" --jobs "$(nproc)" --plots | tee out/matrix/acceptance.txt
MATRIX_RC=${PIPESTATUS[0]}
set -e

# Visibility: the shipped [visibility] example (Walker 24/3/1 TLEs, three
# stations, flag bits 0-11) over 24 h from its TLE epoch, and 7 days.
V=build/host/bin/bins-visibility
CFG=firmware/config/default.toml
EPOCH=2026-12-17T00:00:00Z
mkdir -p out/visibility
echo
echo "== bins-visibility --config $CFG --start $EPOCH --duration-h 24 (the flags bins-fw publishes)"
"$V" --config "$CFG" --start "$EPOCH" --duration-h 24 --format table | tee out/visibility/windows-24h.txt
"$V" --config "$CFG" --start "$EPOCH" --duration-h 24 --format png --out out/visibility/timeline-24h.png \
  --elevation WALKER-001-001,DNIPRO
"$V" --config "$CFG" --start "$EPOCH" --duration-h 168 --format png --out out/visibility/timeline-7d.png
echo "== the same config from now, 2 h: what bins-fw --config $CFG publishes at this moment"
"$V" --config "$CFG" --start now --duration-h 2 --format table | tee out/visibility/windows-now.txt

echo
echo "Paper reproduction: out/paper/summary.json, errors.png, rates.png; out/flight-paper-sensor/"
echo "Estimation matrix:  out/matrix/matrix.md, acceptance.json, acceptance.txt;"
echo "                    plots per profile: out/matrix/<profile>-<gyro>/<filter>/rates.png (truth, estimate"
echo "                    +-3 sigma, NEES over time) and errors.png"
echo "Run-0 traces: */errors.csv; run-0 gyro samples (bins-replay input): */gyro.csv"
echo "Visibility: out/visibility/windows-24h.txt, timeline-24h.png, timeline-7d.png, windows-now.txt"

# One results file (out/RESULTS.md and the committed tests/RESULTS.md) from
# these outputs and the test suite's reports in build/host, stamped with the
# commit; what has not run at this build is listed as "not run".
echo
/usr/bin/python3 toolchain/make-results.py
if [ "$MATRIX_RC" -ne 0 ]; then
  echo "estimation matrix: some targets FAILED (out/matrix/acceptance.txt)" >&2
  exit 1
fi

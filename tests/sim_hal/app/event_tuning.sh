#!/usr/bin/env bash
# The flight filter's programme-event tuning on the three cases that bound it
# (the figures quoted beside stage_step_turn_probability and
# quiet_stay_probability in filter_params.hpp and in acceptance.py's
# paper-gyro deviation): 200 runs, seed 1, of
#   - paper truth with the paper's gyro (sensor-paper2012.toml): settled NEES
#     and its chi-square band, settled p99 per stage (target 0.020);
#   - paper truth with the realistic gyro (adis16350): settled NEES, band;
#   - gust truth, realistic gyro: RMS against sqrt(floor^2 + 0.0122^2), the
#     floor the paper/adis RMS (acceptance.py's gust check; 0.0122 the
#     oracle's gust RMS in tests/RESULTS.md).
# Usage: event_tuning.sh BIN_DIR SHARE STAY [WORK_DIR] [KEY=VALUE ...]
#   e.g. tests/sim_hal/app/event_tuning.sh build/host/bin 0.05 0.99999
# KEY=VALUE: further [filter.flight] keys (e.g. turn_stay_probability=0.999);
# the paper gyro's run keeps the sensor's own keys of sensor-paper2012.toml.
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: $0 BIN_DIR SHARE STAY [WORK_DIR] [KEY=VALUE ...]" >&2; exit 2; }
bin=$1 share=$2 stay=$3
shift 3
work=$(mktemp -d)
if [[ $# -gt 0 && $1 != *=* ]]; then work=$1; shift; fi
src=$(cd "$(dirname "$0")/../../.." && pwd)
sensor=$src/firmware/config/sensor-paper2012.toml
mkdir -p "$work"
extra=() extra_pg=()
for kv in "$@"; do
  [[ $kv == *=* ]] || { echo "$0: not KEY=VALUE: $kv" >&2; exit 2; }
  extra+=("${kv%%=*} = ${kv#*=}")
  grep -q "^${kv%%=*} " "$sensor" || extra_pg+=("${kv%%=*} = ${kv#*=}")
done
head=$(printf '[filter.flight]\nstage_step_turn_probability = %s\nquiet_stay_probability = %s' "$share" "$stay")
{ echo "$head"; printf '%s\n' "${extra[@]}"; printf '[sim.error_model]\npreset = "adis16350"\n'; } >"$work/adis.toml"
{ echo "$head"; printf '%s\n' "${extra_pg[@]}"; grep -v '^\[filter.flight\]' "$sensor"; } >"$work/paper-gyro.toml"
run() { "$bin/bins-sim" --filter flight --runs 200 --seed 1 --jobs 2 --no-plot --quiet "$@"; }
run --dynamics paper --config "$work/adis.toml" --out "$work/paper-adis"
run --dynamics gust --config "$work/adis.toml" --out "$work/gust-adis"
run --dynamics paper --config "$work/paper-gyro.toml" --out "$work/paper-gyro"
/usr/bin/python3 - "$work" "$share" "$stay" "$*" <<'EOF'
import json, sys
w, share, stay, extra = sys.argv[1:]
pa, gu, pg = (json.load(open(f"{w}/{t}/summary.json")) for t in ("paper-adis", "gust-adis", "paper-gyro"))
lim = (pa["flight"]["rms_dps"] ** 2 + 0.0122 ** 2) ** 0.5
p99 = [max(s["settled_p99_abs_error_dps"]) for s in pg["stages"]]
print(f"share {share} stay {stay}" + (f" {extra}" if extra else ""))
print(f"  paper gyro: settled NEES {pg['nees']['mean']:.3f} band {pg['nees']['band95']}, "
      f"settled p99 per stage {p99}")
print(f"  paper/adis: settled NEES {pa['nees']['mean']:.3f} band {pa['nees']['band95']}, RMS {pa['flight']['rms_dps']:.4f}")
print(f"  gust/adis: RMS {gu['flight']['rms_dps']:.4f}, limit {lim:.4f}")
in_band = lambda s: 'yes' if s['nees']['band95'][0] <= s['nees']['mean'] <= s['nees']['band95'][1] else 'no'
print(f"  settled p99 <= 0.020: {'met' if max(p99) <= 0.020 else 'not met'}; NEES in band: paper gyro "
      f"{in_band(pg)}, paper/adis {in_band(pa)}; gust check {'met' if gu['flight']['rms_dps'] <= lim else 'not met'}")
EOF

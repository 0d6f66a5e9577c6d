#!/usr/bin/env bash
# Plate-speed study on the reduced cap-cover model (scenarios/cap_cover_small.toml):
# the same model lifted at 0.1, 0.05 and 0.025 m/s (ramps 0.05 / 0.2 / 0.2 s), the load on
# the plate at 0.2, 0.5, 1, 2 and 3 cm of lift. Quasi-static means the curve no longer
# changes when the speed is lowered. Usage: bash docs/scripts/cap_cover_speed_study.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/speed_study}
mkdir -p "$out"
src=scenarios/cap_cover_small.toml
run() {  # speed ramp time: the plate and the two skirts move together
  local sets=(--set "stage.lift.max_time_s=$3")
  for w in plate skirt_left skirt_right; do
    sets+=(--set "stage.lift.wall.$w.velocity_m_per_s=[0.0,$1]" --set "stage.lift.wall.$w.ramp_s=$2")
  done
  ./build/claydem run "$src" "${sets[@]}" --out "$out/v$1" --quiet
}
run 0.1 0.05 0.35
run 0.05 0.2 0.7
run 0.025 0.2 1.3
python3 - "$out" <<'PY'
import csv, sys
out = sys.argv[1]
print("speed m/s | load kPa at 0.2 / 0.5 / 1 / 2 / 3 cm | max kPa (to 3 cm)")
for v in ["0.1", "0.05", "0.025"]:
    rows = [r for r in csv.DictReader(open(f"{out}/v{v}/history.csv")) if r["stage"] == "lift"]
    d = lambda r: float(r["plate_displacement_m"])
    vals = [float(min(rows, key=lambda r: abs(d(r) - t))["plate_load_kPa"]) for t in (0.002, 0.005, 0.01, 0.02, 0.03)]
    mx = max(float(r["plate_load_kPa"]) for r in rows if d(r) <= 0.03)
    print(f"{v} | " + " / ".join(f"{x:.1f}" for x in vals) + f" | {mx:.1f}")
PY

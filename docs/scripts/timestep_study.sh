#!/usr/bin/env bash
# Timestep study on the reduced cap-cover model (scenarios/cap_cover_small.toml, plate
# lifted 8 cm): the same scenario with timestep_safety 0.2 (the default), 0.3 and 0.4, each
# for seeds 1-3. The question (docs/cap_cover_studies.md, "Timestep"): would a larger
# timestep, fewer steps for the same lift, change the answer? Compares the load at 1, 2, 4
# and 8 cm of lift, the first crack and the broken bonds, seed by seed, and the steps of
# the settling and the lift (the ERDF generation keeps its own timestep, safety 0.2).
# Usage: bash docs/scripts/timestep_study.sh [OUTDIR] [CLAYDEM]   (default results/timestep_study,
#        build/claydem)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/timestep_study}
exe=${2:-./build/claydem}
mkdir -p "$out"
src=scenarios/cap_cover_small.toml
if [ "${REPORT_ONLY:-0}" != 1 ]; then  # REPORT_ONLY=1: tabulate the runs already in OUTDIR
  for s in 0.2 0.3 0.4; do
    for seed in 1 2 3; do
      rm -rf "$out/safety_${s}_seed$seed"
      "$exe" run "$src" --set simulation.timestep_safety="$s" --seed "$seed" --quiet \
        --out "$out/safety_${s}_seed$seed"
    done
  done
fi
python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
print("| safety | seed | dt (s) | settle steps | lift steps | lift wall s | load kPa at 1 / 2 / 4 / 8 cm | first crack cm | broken bonds |")
print("|---|---|---|---|---|---|---|---|---|")
for s in ["0.2", "0.3", "0.4"]:
    for seed in (1, 2, 3):
        d = f"{out}/safety_{s}_seed{seed}"
        j = json.load(open(f"{d}/summary.json"))
        st = {x["name"]: x for x in j["stages"]}
        rows = list(csv.DictReader(open(f"{d}/load_curve.csv")))
        at = lambda t: float(min(rows, key=lambda r: abs(float(r["plate_displacement_m"]) - t))["plate_load_kPa"])
        fc = j.get("first_crack_displacement_m")
        print(f"| {s} | {seed} | {st['lift']['timestep_s']:.3g} | {st['settle']['steps']} | "
              f"{st['lift']['steps']} | {st['lift']['wall_time_s']:.1f} | "
              + " / ".join(f"{at(t):.1f}" for t in (0.01, 0.02, 0.04, 0.08))
              + " | " + ("none" if fc is None else f"{100 * fc:.2f}")
              + f" | {j['broken_bonds_tensile'] + j['broken_bonds_shear']} |")
PY

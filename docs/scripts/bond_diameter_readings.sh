#!/usr/bin/env bash
# The paper's C_n = a_n D_min / 2 read two ways (docs/validation.md, "D_min: the pair's or
# the sample's"): bond_diameter = "pair" (the smaller disc of each pair, the default) and
# "sample" (the sample's smallest disc). Runs Table 3's four rules (unconfined compression
# and direct tension) and Table 4 (the same, biaxial 20/40/80 kPa, and the Brazilian test)
# under the "sample" reading, seed 1, and prints both readings side by side (the "pair"
# runs too; READINGS=sample runs only the "sample" ones).
#   bash docs/scripts/bond_diameter_readings.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
CLAYDEM=${CLAYDEM:-build/claydem}
OUT=${OUT:-results/bond_diameter}
mkdir -p "$OUT"
runs=(clay_table3_pfc clay_table3_law1 clay_table3_law2 clay_table3_law3 clay_table4 clay_table4_brazilian)
for reading in ${READINGS:-sample pair}; do
  for r in "${runs[@]}"; do
    d="$OUT/${r}_$reading"
    [ -f "$d/summary.json" ] && continue
    "$CLAYDEM" run "scenarios/paper/$r.toml" --set "pair.0.bond_diameter=\"$reading\"" \
      --threads "${THREADS:-2}" --quiet --out "$d" > "$d.log" 2>&1 || echo "$r ($reading): failed, see $d.log"
  done
done
/usr/bin/python3 - "$OUT" "${runs[@]}" <<'PY'
import json, os, sys
out, runs = sys.argv[1], sys.argv[2:]
def s(r, reading):
    p = os.path.join(out, f"{r}_{reading}", "summary.json")
    return json.load(open(p)) if os.path.exists(p) else {}
def f(d, k, fmt="{:.3g}"):
    return fmt.format(d[k]) if isinstance(d.get(k), (int, float)) else "-"
print("| run | reading | E (MPa) | Rc (kPa) | Rt direct (kPa) | Rt Brazilian (kPa) | C (kPa) | phi (deg) |")
print("|---|---|---|---|---|---|---|---|")
for r in runs:
    for reading in ("pair", "sample"):
        d = s(r, reading)
        print(f"| {r} | {reading} | {f(d,'young_modulus_MPa')} | {f(d,'peak_stress_kPa')} | "
              f"{f(d,'tensile_strength_kPa')} | {f(d,'brazilian_tensile_strength_kPa')} | "
              f"{f(d,'cohesion_kPa')} | {f(d,'friction_angle_deg')} |")
for reading in ("pair", "sample"):
    rc = [s(r, reading).get("peak_stress_kPa") for r in runs[:4]]
    rc = [x for x in rc if isinstance(x, (int, float))]
    if rc:
        print(f"Table 3 under '{reading}': Rc {min(rc):.0f} - {max(rc):.0f} kPa, ratio {max(rc)/min(rc):.2f}")
PY

#!/usr/bin/env bash
# How far can law 2 push Rc / Rt? The Table 4 calibration recipe (law 2, n 15.93 %,
# D_max/D_min 3) reduced to 2000 discs, unconfined compression and direct tension, at
# corners of the free parameters other than the strengths: ks/kn from 0.1 to 1 and mu
# from 0.2 to 3 (a_n 100, a_s 400 kN/m as Table 4, so that no bond reaches its shear
# strength first). Table 1 asks for Rc / Rt = 170 / 10 = 17 (docs/calibration.md).
# Prints a table and writes $OUT/rc_rt_grid.csv; about 2 minutes on 2 cores.
#   bash docs/scripts/rc_rt_grid.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
CLAYDEM=${CLAYDEM:-build/claydem}
OUT=${OUT:-results/rc_rt_grid}
mkdir -p "$OUT"
base=scenarios/calibration/clay_table4_lab.toml
csv="$OUT/rc_rt_grid.csv.tmp"
echo "kn_N_per_m,ks_N_per_m,mu,E_MPa,Rc_kPa,Rt_kPa,Rc_over_Rt,bonds_yielded_in_shear,broken_tensile,broken_shear" > "$csv"
# kn stays 1e7 N/m (Table 4); ks and mu vary
for combo in "1.0e7 0.2" "2.5e6 0.2" "1.0e7 1.0" "2.5e6 1.0" "1.0e6 0.5" "1.0e7 3.0"; do
  read -r ks mu <<<"$combo"
  name="ks${ks}_mu${mu}"
  "$CLAYDEM" run "$base" --set erdf.0.count=2000 --set "material.clay.ks_N_per_m=$ks" \
      --set "material.clay.mu=$mu" --set "title=\"Rc/Rt grid: $name\"" \
      --threads "${THREADS:-2}" --quiet --out "$OUT/$name" > /dev/null
  /usr/bin/python3 - "$OUT/$name/summary.json" "$ks" "$mu" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["tests"]
print(",".join(str(v) for v in [1.0e7, sys.argv[2], sys.argv[3], s["young_modulus_MPa"],
      s["peak_stress_kPa"], s["tensile_strength_kPa"],
      s["peak_stress_kPa"] / s["tensile_strength_kPa"],
      sum(x["bonds_yielded_in_shear"] for x in t), sum(x["broken_bonds_tensile"] for x in t),
      sum(x["broken_bonds_shear"] for x in t)]))
PY
done
mv "$csv" "$OUT/rc_rt_grid.csv"
/usr/bin/python3 - "$OUT/rc_rt_grid.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("| ks/kn | mu | E (MPa) | Rc (kPa) | Rt (kPa) | Rc/Rt | bonds yielded in shear | broken tensile / shear |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {float(r['ks_N_per_m'])/float(r['kn_N_per_m']):g} | {r['mu']} | {float(r['E_MPa']):.2f} | "
          f"{float(r['Rc_kPa']):.1f} | {float(r['Rt_kPa']):.2f} | {float(r['Rc_over_Rt']):.2f} | "
          f"{r['bonds_yielded_in_shear']} | {r['broken_tensile']} / {r['broken_shear']} |")
PY

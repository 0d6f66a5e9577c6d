#!/usr/bin/env bash
# How far does each contact term that resists rotation move Rc / Rt? The Table 4 recipe
# (5000 discs, n 15.93 %, D_max/D_min 3, law 2, kn = ks = 1e7 N/m, a_n 100, a_s 400 kN/m,
# mu 0.2; scenarios/calibration/clay_table4_lab.toml), unconfined compression and direct
# tension on one sample per point, across a grid of each term's parameter
# (docs/calibration.md, "Contacts that resist rotation"):
#   rolling      rolling_friction mu_r (rolling_stiffness 10)
#   rolling_mu1  the same with contact friction mu = 1.0
#   flat_joint   flat_joint_radius (4 elements)
#   bond_range   bond_range
# Writes $OUT/rc_rt_map.csv and $OUT/rc_rt_map.png. COUNT=2000 (the run in
# docs/calibration.md) took 6 minutes on 2 cores; the 5000-disc default takes longer.
#   bash scripts/rc_rt_map.sh
set -euo pipefail
cd "$(dirname "$0")/.."
CLAYDEM=${CLAYDEM:-build/claydem}
OUT=${OUT:-results/rc_rt_map}
COUNT=${COUNT:-5000}
mkdir -p "$OUT"
base=scenarios/calibration/clay_table4_lab.toml
csv="$OUT/rc_rt_map.csv.tmp"
echo "mechanism,parameter,value,E_MPa,Rc_kPa,Rt_kPa,Rc_over_Rt,broken_tensile,broken_shear" > "$csv"
run_point() {  # mechanism parameter value mu extra-keys...
  local mech=$1 par=$2 val=$3 mu=$4; shift 4
  local name="${mech}_${val}"
  local keys=""
  for k in "$@"; do keys="$keys\\n$k"; done
  sed -e "s/^count = 5000/count = $COUNT/" -e "0,/^mu = 0.2/s//mu = $mu/" \
      -e "s|^as_N_per_m = 4.0e5|as_N_per_m = 4.0e5$keys|" \
      -e "s|^title = .*|title = \"Rc/Rt map: $mech $par = $val\"|" "$base" > "$OUT/$name.toml"
  if ! "$CLAYDEM" run "$OUT/$name.toml" --threads "${THREADS:-2}" --quiet --out "$OUT/$name" > "$OUT/$name.log" 2>&1; then
    echo "$mech,$par,$val,nan,nan,nan,nan,nan,nan" >> "$csv"
    echo "$name: failed ($(grep -o 'overlap by [0-9.]*%' "$OUT/$name.log" | head -1))"
    return
  fi
  /usr/bin/python3 - "$OUT/$name/summary.json" "$mech" "$par" "$val" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["tests"]
print(",".join(str(v) for v in sys.argv[2:5] + [s["young_modulus_MPa"], s["peak_stress_kPa"],
      s["tensile_strength_kPa"], s["peak_stress_kPa"] / s["tensile_strength_kPa"],
      sum(x["broken_bonds_tensile"] for x in t), sum(x["broken_bonds_shear"] for x in t)]))
PY
  tail -1 "$csv"
}
run_point point none 0 0.2
for v in 0.3 1 3; do run_point rolling rolling_friction $v 0.2 "rolling_friction = $v" "rolling_stiffness = 10.0"; done
for v in 0.3 1 3; do run_point rolling_mu1 rolling_friction $v 1.0 "rolling_friction = $v" "rolling_stiffness = 10.0"; done
for v in 0.5 1 2; do run_point flat_joint flat_joint_radius $v 0.2 'bond_model = \"flat_joint\"' "flat_joint_radius = $v"; done
for v in 0.25 0.5 1; do run_point bond_range bond_range $v 0.2 "bond_range = $v"; done
mv "$csv" "$OUT/rc_rt_map.csv"
/usr/bin/python3 scripts/plot_rc_rt_map.py "$OUT/rc_rt_map.csv" "$OUT/rc_rt_map.png"

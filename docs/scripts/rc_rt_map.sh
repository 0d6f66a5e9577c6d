#!/usr/bin/env bash
# How far does each contact term that resists rotation move Rc / Rt? The Table 4 recipe
# (5000 discs, n 15.93 %, D_max/D_min 3, law 2, kn = ks = 1e7 N/m, a_n 100, a_s 400 kN/m,
# mu 0.2; scenarios/calibration/clay_table4_lab.toml), across a grid of each term's
# parameter (docs/calibration.md, "Contacts that resist rotation"). Each point: one
# sample with unconfined compression (to 15 % strain: held rotations put the peak past
# the default 8 %) and direct tension (E, Rc, Rt), one with biaxial tests at 20, 40 and
# 80 kPa (C, phi; the deviator at 8 % strain where no peak comes first), and a Brazilian
# test on a square sample of the same recipe (scenarios/paper/clay_table4_brazilian.toml,
# the same disc sizes). A run that stops (half a radius of overlap) leaves its figures nan:
#   rolling        rolling_friction mu_r (rolling_stiffness 10), contact friction 0.2
#   rolling_mu1    the same with contact friction 1.0
#   rolling_held   contact friction mu, with mu_r 3 (the rolling limit past its effect)
#                  and ks = kn / 4 (the recipe of the Table 1 clay's calibration)
#   flat_joint     flat_joint_radius (4 elements)
#   bond_range     bond_range
# Writes $OUT/rc_rt_map.csv and $OUT/rc_rt_map.png. COUNT=2000 (the run in
# docs/calibration.md) takes about 30 minutes on 2 cores; the 5000-disc default longer.
#   COUNT=2000 bash docs/scripts/rc_rt_map.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
CLAYDEM=${CLAYDEM:-build/claydem}
OUT=${OUT:-results/rc_rt_map}
COUNT=${COUNT:-5000}
THREADS=${THREADS:-2}
mkdir -p "$OUT"
lab=scenarios/calibration/clay_table4_lab.toml
bra=scenarios/paper/clay_table4_brazilian.toml
# the Brazilian sample (0.15 m x 0.15 m) with the discs of the 0.1 m x 0.2 m one
bcount=$(( (COUNT * 9 + 4) / 8 ))
csv="$OUT/rc_rt_map.csv.tmp"
echo "mechanism,parameter,value,E_MPa,Rc_kPa,strain_at_peak,Rt_kPa,Rt_brazilian_kPa,Rc_over_Rt,Rc_over_Rt_brazilian,C_kPa,phi_deg,broken_tensile,broken_shear" > "$csv"
run_point() {  # mechanism parameter value mu --set-keys...
  local mech=$1 par=$2 val=$3 mu=$4; shift 4
  local name="${mech}_${val}"
  local sets=(--set "material.clay.mu=$mu" --set "title=\"Rc/Rt map: $mech $par = $val\"")
  [ -z "${KS:-}" ] || sets+=(--set "material.clay.ks_N_per_m=$KS")
  for k in "$@"; do sets+=(--set "pair.0.$k"); done
  run() {  # folder, then the scenario and its extra keys
    local dir=$1; shift
    "$CLAYDEM" run "$@" "${sets[@]}" --threads "$THREADS" --quiet --out "$OUT/$dir" > "$OUT/$dir.log" 2>&1 ||
      echo "$dir: failed ($(grep -ho 'overlap by [0-9.]*%' "$OUT/$dir.log" | head -1))" >&2
  }
  run "$name" "$lab" --set "erdf.0.count=$COUNT" --set lab.max_axial_strain=0.15
  run "${name}_brazilian" "$bra" --set "erdf.0.count=$bcount"
  # confined: the deviator at the default 8 % strain where no peak comes first
  run "${name}_biaxial" "$lab" --set "erdf.0.count=$COUNT" --set 'lab.tests=["biaxial"]' \
    --set 'lab.confining_pressures_kPa=[20, 40, 80]'
  /usr/bin/python3 - "$OUT/$name" "$mech" "$par" "$val" >> "$csv" <<'PY'
import json, os, sys
folder = sys.argv[1]
def load(f):
    p = os.path.join(f, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else {}
s, b, x = load(folder), load(folder + "_brazilian"), load(folder + "_biaxial")
nan = float("nan")
rc, rt = s.get("peak_stress_kPa", nan), s.get("tensile_strength_kPa", nan)
rb = b.get("brazilian_tensile_strength_kPa", nan)
tests = s.get("tests", []) + b.get("tests", [])
print(",".join(str(v) for v in sys.argv[2:5] + [
    s.get("young_modulus_MPa", nan), rc, s.get("strain_at_peak", nan), rt, rb, rc / rt, rc / rb,
    x.get("cohesion_kPa", nan), x.get("friction_angle_deg", nan),
    sum(t["broken_bonds_tensile"] for t in tests), sum(t["broken_bonds_shear"] for t in tests)]))
PY
  tail -1 "$csv"
}
run_point point none 0 0.2
for v in 0.3 1 3; do run_point rolling rolling_friction $v 0.2 "rolling_friction=$v" "rolling_stiffness=10.0"; done
for v in 0.3 1 3; do run_point rolling_mu1 rolling_friction $v 1.0 "rolling_friction=$v" "rolling_stiffness=10.0"; done
for v in 0.3 0.5 0.8; do KS=2.5e6 run_point rolling_held mu $v $v "rolling_friction=3.0" "rolling_stiffness=10.0"; done
for v in 0.5 1 2; do run_point flat_joint flat_joint_radius $v 0.2 'bond_model="flat_joint"' "flat_joint_radius=$v"; done
for v in 0.25 0.5 1; do run_point bond_range bond_range $v 0.2 "bond_range=$v"; done
mv "$csv" "$OUT/rc_rt_map.csv"
/usr/bin/python3 docs/scripts/plot_rc_rt_map.py "$OUT/rc_rt_map.csv" "$OUT/rc_rt_map.png"

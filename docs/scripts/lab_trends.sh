#!/usr/bin/env bash
# The paper's section 3.2 trends, measured: the Table 4 clay (law 2) at 2000 discs,
# unconfined compression and direct tension, one micro parameter varied at a time:
#   kn = ks x {0.5, 1, 2} (E linear in kn?), a_n x {0.5, 1, 2} (Rt falls with a_n?),
#   a_s x {0.5, 1, 2} (Rt independent of a_s? Rc?), mu {0.1, 0.2, 0.4} (Rc?);
#   and the stiffness convention: kn = ks = 1e7 N/m as the contact stiffness instead of
#   the particle stiffness (series: contact 5e6 N/m).
# Results in results/trends/<name>/; docs/scripts/validation.py tabulates and plots them.
#   bash docs/scripts/lab_trends.sh        (about 15 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
CLAYDEM=${CLAYDEM:-build/claydem}
OUT=${OUT:-results/trends}
mkdir -p "$OUT"
# the Table 4 recipe with unconfined compression and direct tension only
base=scenarios/calibration/clay_table4_lab.toml
# every variant: 2000 discs at the porosity they reach
common=(--set erdf.0.count=2000 --set erdf.0.porosity=0.163)
declare -A variants=(
  [base]=""
  [kn_x0.5]="material.clay.kn_N_per_m=5.0e6 material.clay.ks_N_per_m=5.0e6"
  [kn_x2]="material.clay.kn_N_per_m=2.0e7 material.clay.ks_N_per_m=2.0e7"
  [an_x0.5]="pair.0.an_N_per_m=5.0e4"
  [an_x2]="pair.0.an_N_per_m=2.0e5"
  [as_x0.5]="pair.0.as_N_per_m=2.0e5"
  [as_x2]="pair.0.as_N_per_m=8.0e5"
  [mu_0.1]="material.clay.mu=0.1"
  [mu_0.4]="material.clay.mu=0.4"
  [stiffness_contact]='pair.0.stiffness="contact" pair.0.kn_N_per_m=1.0e7 pair.0.ks_N_per_m=1.0e7'
)
running=0
for name in "${!variants[@]}"; do
  if [ -f "$OUT/$name/summary.json" ] && [ -z "${FORCE:-}" ]; then echo "have $name"; continue; fi
  sets=("${common[@]}" --set "title=\"trend study: $name\"")
  for kv in ${variants[$name]}; do sets+=(--set "$kv"); done
  echo "run  $name"
  ( "$CLAYDEM" run "$base" "${sets[@]}" --threads 1 --quiet --out "$OUT/$name" \
      > "$OUT/$name.log" 2>&1 || echo "FAILED $name (see $OUT/$name.log)" ) &
  running=$((running + 1))
  if [ $running -ge 2 ]; then wait -n || true; running=$((running - 1)); fi
done
wait

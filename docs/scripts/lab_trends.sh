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
mkdir -p "$OUT/scenarios"
base=scenarios/paper/clay_table4.toml
variant() {  # name, sed expressions...
  local name=$1; shift
  sed -e 's/^count = 5000/count = 2000/' -e 's/^porosity = 0.1593/porosity = 0.163/' \
      -e 's/^tests = .*/tests = ["unconfined", "tension"]/' -e '/^confining_pressures_kPa/d' \
      -e "s/^title = .*/title = \"trend study: $name\"/" "$@" "$base" > "$OUT/scenarios/$name.toml"
}
variant base
variant kn_x0.5 -e '/name = "clay"/,/mu/{s/^kn_N_per_m = 1.0e7/kn_N_per_m = 5.0e6/;s/^ks_N_per_m = 1.0e7/ks_N_per_m = 5.0e6/}'
variant kn_x2 -e '/name = "clay"/,/mu/{s/^kn_N_per_m = 1.0e7/kn_N_per_m = 2.0e7/;s/^ks_N_per_m = 1.0e7/ks_N_per_m = 2.0e7/}'
variant an_x0.5 -e 's/^an_N_per_m = 1.0e5/an_N_per_m = 5.0e4/'
variant an_x2 -e 's/^an_N_per_m = 1.0e5/an_N_per_m = 2.0e5/'
variant as_x0.5 -e 's/^as_N_per_m = 4.0e5/as_N_per_m = 2.0e5/'
variant as_x2 -e 's/^as_N_per_m = 4.0e5/as_N_per_m = 8.0e5/'
variant mu_0.1 -e '/name = "clay"/,/mu/{s/^mu = 0.2/mu = 0.1/}'
variant mu_0.4 -e '/name = "clay"/,/mu/{s/^mu = 0.2/mu = 0.4/}'
variant stiffness_contact -e 's/^bond_rule = "law2"/bond_rule = "law2"\nstiffness = "contact"\nkn_N_per_m = 1.0e7\nks_N_per_m = 1.0e7/'
running=0
for f in "$OUT"/scenarios/*.toml; do
  name=$(basename "$f" .toml)
  if [ -f "$OUT/$name/summary.json" ] && [ -z "${FORCE:-}" ]; then echo "have $name"; continue; fi
  echo "run  $name"
  ( "$CLAYDEM" run "$f" --threads 1 --quiet --out "$OUT/$name" > "$OUT/$name.log" 2>&1 \
      || echo "FAILED $name (see $OUT/$name.log)" ) &
  running=$((running + 1))
  if [ $running -ge 2 ]; then wait -n || true; running=$((running - 1)); fi
done
wait

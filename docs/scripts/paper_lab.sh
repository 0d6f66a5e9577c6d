#!/usr/bin/env bash
# Runs the paper's laboratory scenarios (scenarios/paper/) into results/paper/, two runs
# at a time with one thread each, then writes docs/validation.md from their summary.json
# files (docs/scripts/validation.py). Takes about an hour on 2 cores.
#   bash docs/scripts/paper_lab.sh            all runs (Table 4: seeds 1, 2, 3)
#   CLAYDEM=path/to/claydem bash docs/scripts/paper_lab.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
CLAYDEM=${CLAYDEM:-build/claydem}
[ -x "$CLAYDEM" ] || { bash scripts/setup.sh && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null && ninja -C build claydem; }
OUT=${OUT:-results/paper}
mkdir -p "$OUT"
jobs=()
for s in 1 2 3; do
  jobs+=("scenarios/paper/clay_table4.toml $s")
  jobs+=("scenarios/paper/clay_table4_brazilian.toml $s")
done
for r in pfc law1 law2 law3; do jobs+=("scenarios/paper/clay_table3_$r.toml 1"); done
jobs+=("scenarios/paper/sand_table2_biaxial.toml 1")
run_one() {
  local f=$1 s=$2 name
  name=$(basename "$f" .toml)_s$s
  if [ -f "$OUT/$name/summary.json" ] && [ -z "${FORCE:-}" ]; then echo "have $name"; return; fi
  echo "run  $name"
  "$CLAYDEM" run "$f" --seed "$s" --threads 1 --quiet --out "$OUT/$name" > "$OUT/$name.log" 2>&1 \
    || { echo "FAILED $name (see $OUT/$name.log)"; return 1; }
}
running=0
for j in "${jobs[@]}"; do
  run_one $j &
  running=$((running + 1))
  if [ $running -ge 2 ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true
[ -n "${SKIP_VALIDATION:-}" ] || /usr/bin/python3 docs/scripts/validation.py "$OUT"

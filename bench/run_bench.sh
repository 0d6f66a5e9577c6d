#!/usr/bin/env bash
# Runs claydem on the peers' benchmark problems (/work/shared/peers/README.md) and compares
# with the peers' PUBLISHED figures (README section 7): LAMMPS, LIGGGHTS and YADE are not
# installed here and are not run; their numbers come from the README, measured on the
# peers' own 2-core machine.
#
#   bench/run_bench.sh                      # P3 10k + 100k, P1 10k, P2; threads 1 and 2; 2 reps
#   REPS=3 P1_50K=1 bench/run_bench.sh      # 3 reps, and P1 50k too
#
# Environment: BUILD (build dir with bench/claydem_peers_bench, default <repo>/build-bench),
#   PEERS (peers folder, read-only; copied to a scratch dir), REPS (2), THREADS ("1 2"),
#   P3_100K_STEPS (10000), P1_50K (0), IDLE_BUSY (0.25: wait before each run until the
#   other processes use less than this fraction of the machine...), IDLE_WAIT (... for at
#   most this many seconds, 120), OUT (result JSON, default bench/results/claydem_<date>.json).
# Repetitions are interleaved like the peers': every configuration once, then again.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
BUILD=${BUILD:-$repo/build-bench}
PEERS=${PEERS:-/work/shared/peers}
REPS=${REPS:-2}
THREADS=${THREADS:-"1 2"}
P3_100K_STEPS=${P3_100K_STEPS:-10000}
P1_50K=${P1_50K:-0}
IDLE_BUSY=${IDLE_BUSY:-0.25}
IDLE_WAIT=${IDLE_WAIT:-120}
date_tag=$(date +%Y%m%d_%H%M%S)
OUT=${OUT:-$here/results/claydem_$date_tag.json}
exe=$BUILD/bench/claydem_peers_bench
[ -x "$exe" ] || { echo "run_bench: $exe not built (ninja -C $BUILD claydem_peers_bench)"; exit 1; }

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp -r "$PEERS" "$scratch/peers"
chmod -R u+w "$scratch/peers"
data=$scratch/peers
runs=$scratch/runs
mkdir -p "$runs"

echo "run_bench: peers' figures are taken from $PEERS/README.md section 7 (peers NOT installed, NOT run)"
echo "run_bench: generating P1 state files in $data (python3 gen.py p1 N)"
(cd "$data" && python3 gen.py p1 10000 >/dev/null)
configs=("p3 10000 10000" "p3 100000 $P3_100K_STEPS" "p1 10000 20000" "p2 10000 10000")
if [ "$P1_50K" = 1 ]; then
  (cd "$data" && python3 gen.py p1 50000 >/dev/null)
  configs+=("p1 50000 20000")
fi

# Fraction of the whole machine busy over one second (from /proc/stat).
busy_fraction() {
  local a b
  a=($(head -1 /proc/stat)); sleep 1; b=($(head -1 /proc/stat))
  local tot=0 idle=0 k
  for k in 1 2 3 4 5 6 7 8; do tot=$((tot + b[k] - a[k])); done
  idle=$((b[4] - a[4] + b[5] - a[5]))
  awk -v t="$tot" -v i="$idle" 'BEGIN { printf "%.3f", (t > 0 ? 1 - i / t : 0) }'
}
wait_idle() {
  local waited=0 f
  while :; do
    f=$(busy_fraction)
    if awk -v f="$f" -v m="$IDLE_BUSY" 'BEGIN { exit !(f < m) }' || [ "$waited" -ge "$IDLE_WAIT" ]; then
      echo "$f"; return
    fi
    waited=$((waited + 1))
  done
}

t_start=$(date +%s)
for rep in $(seq 1 "$REPS"); do
  for cfg in "${configs[@]}"; do
    read -r prob n steps <<<"$cfg"
    for t in $THREADS; do
      tag=${prob}_N${n}_t${t}_r${rep}
      busy=$(wait_idle)
      echo "== $tag (steps $steps, machine busy before: $busy)"
      "$exe" --problem "$prob" --n "$n" --steps "$steps" --threads "$t" --reps 1 \
             --data "$data" --json "$runs/$tag.json"
      echo "$busy" >"$runs/$tag.busy"
    done
  done
done
t_end=$(date +%s)
echo "run_bench: total $((t_end - t_start)) s"

mkdir -p "$(dirname "$OUT")"
python3 "$here/report.py" --runs "$runs" --peers "$PEERS/README.md" --out "$OUT" \
        --command "REPS=$REPS THREADS=\"$THREADS\" P3_100K_STEPS=$P3_100K_STEPS P1_50K=$P1_50K bench/run_bench.sh"
echo "run_bench: wrote $OUT"

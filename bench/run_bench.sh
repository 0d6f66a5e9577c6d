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
#   P3_100K_STEPS (10000), P1_50K (0), VISCOUS (1: also P1 10k and P3 10k with the
#   viscous-dashpot damping variant), IDLE_BUSY (0.25: wait before each run until the
#   other processes use less than this fraction of the machine...), IDLE_WAIT (... for at
#   most this many seconds, 120), RETRIES (2: rerun a run that was CONTENDED, i.e. whose
#   process CPU time / wall time < 0.9 x threads, at most this many times; every run is
#   kept, report.py takes the median of the uncontended ones), RUN_TIMEOUT (300 s per run),
#   OUT (result JSON, default bench/results/claydem_<date>.json).
# Repetitions are interleaved like the peers': every configuration once, then again.
# This machine may be shared: a run's CPU time / wall time tells whether it had the cores.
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
RETRIES=${RETRIES:-2}
RUN_TIMEOUT=${RUN_TIMEOUT:-300}
VISCOUS=${VISCOUS:-1}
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
# problem N steps damping
configs=("p3 10000 10000 local" "p3 100000 $P3_100K_STEPS local" "p1 10000 20000 local"
         "p2 10000 10000 local")
if [ "$VISCOUS" = 1 ]; then
  configs+=("p3 10000 10000 viscous" "p1 10000 20000 viscous")
fi
if [ "$P1_50K" = 1 ]; then
  (cd "$data" && python3 gen.py p1 50000 >/dev/null)
  configs+=("p1 50000 20000 local")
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
# 0 when the run in $1 (JSON) had its cores (cpu/wall >= 0.9 x threads), 1 otherwise.
contended() {
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); x=r["runs"][0]
sys.exit(0 if x["cpu_s"] < 0.9 * r["threads"] * x["loop_s"] else 1)' "$1" && return 0 || return 1
}
for rep in $(seq 1 "$REPS"); do
  for cfg in "${configs[@]}"; do
    read -r prob n steps damp <<<"$cfg"
    for t in $THREADS; do
      for try in $(seq 0 "$RETRIES"); do
        tag=${prob}_N${n}_${damp}_t${t}_r${rep}_try${try}
        busy=$(wait_idle)
        echo "== $tag (steps $steps, machine busy before: $busy)"
        echo "$busy" >"$runs/$tag.busy"
        if ! timeout "$RUN_TIMEOUT" "$exe" --problem "$prob" --n "$n" --steps "$steps" \
               --threads "$t" --reps 1 --damping "$damp" --data "$data" --json "$runs/$tag.json"; then
          echo "   run failed or timed out after $RUN_TIMEOUT s"
          rm -f "$runs/$tag.json"
          echo "$tag timeout" >>"$runs/failed.txt"
          continue
        fi
        if contended "$runs/$tag.json"; then
          echo "   CONTENDED (cpu/wall < 0.9 x threads: other processes were running)"
          continue
        fi
        break
      done
    done
  done
done
t_end=$(date +%s)
echo "run_bench: total $((t_end - t_start)) s"

mkdir -p "$(dirname "$OUT")"
python3 "$here/report.py" --runs "$runs" --peers "$PEERS/README.md" --out "$OUT" \
        --command "REPS=$REPS THREADS=\"$THREADS\" P3_100K_STEPS=$P3_100K_STEPS P1_50K=$P1_50K bench/run_bench.sh"
echo "run_bench: wrote $OUT"

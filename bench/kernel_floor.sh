#!/usr/bin/env bash
# The floor of the step on P3 10k (docs/performance.md, "The roofline of the step"): how much
# of the step the pair law's logic and the force gather's passes cost, measured by cutting
# them out, and what adding each block's records into the particles' sums right after the
# block (a scatter, instead of the gather) costs.
#
#   bash bench/kernel_floor.sh [OUT.txt]     (default bench/results/kernel_floor_DATE.txt)
#
# Builds claydem_peers_bench five more times from this checkout's HEAD with
# bench/kernel_floor.patch applied (in a temporary git worktree), CLAYDEM_KERNEL_FLOOR =
#   1  the law cut to its linear springs: fn = kn overlap, fs += ks vs dt, no Coulomb
#      limit, no bond, no flag logic, no energy sums; the pair's loads, its geometry and
#      its stores as they are;
#   2  no law: each pair's geometry and zero records only;
#   3  the law as it is, the gather without its passes over the contacts' and the walls'
#      records (each block's sums zeroed and written out) and no gravity: no force reaches
#      the discs, and the bed holds still at its initial state (its pairs, its live ones);
#   4  floors 1 and 3 together: the springs alone, no gather passes;
#   5  the law and the physics as they are, each block of 1024 pairs' records added into
#      the particles' sums (n x 4 doubles) right after the block, in pair order, and the
#      gather's passes replaced by taking those sums: another order of each particle's sum
#      (other bits), one thread only.
# Then, beside the checkout's own build/bench/claydem_peers_bench (built first: cmake --build
# build), on P3 10k, 1 thread:
#   * instructions per particle-step by function, AVX2 path: cachegrind at 300 and 600 steps,
#     the difference over 300 x 10,000 particle-steps (valgrind cannot run AVX-512; it
#     counts each byte of a `rep stosb` as an instruction: glibc's memset of the gather's
#     block sums, listed apart);
#   * particle-steps/s on each vector path the machine has, 800 steps x 5 repetitions (the
#     median), the builds alternated three times (not floor 2, which has no contact forces
#     and whose bed falls; floor 1's bed, without a Coulomb limit, loosens within a few
#     thousand steps);
#   * LAMMPS on the same problem when `lmp` is installed (scripts/setup.sh --peers).
# Needs valgrind (cg_annotate; Debian's valgrind, not installed by scripts/setup.sh), git,
# cmake, ninja, python3.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
base=$root/build/bench/claydem_peers_bench
[ -x "$base" ] || { echo "kernel_floor: build the checkout first (cmake --build build)" >&2; exit 2; }
command -v valgrind > /dev/null || { echo "kernel_floor: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
peers=$(cd "$root/../shared/peers" 2> /dev/null && pwd) ||
  { echo "kernel_floor: ../shared/peers (the peers' problems) not found" >&2; exit 2; }
out=${1:-$root/bench/results/kernel_floor_$(date +%Y%m%d_%H%M%S).txt}
tmp=$(mktemp -d)
cleanup() {
  git -C "$root" worktree remove --force "$tmp/src" 2> /dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
git -C "$root" worktree add -q --detach "$tmp/src" HEAD
git -C "$tmp/src" apply "$root/bench/kernel_floor.patch"
for v in 1 2 3 4 5; do
  cmake -S "$tmp/src" -B "$tmp/b$v" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS="-DCLAYDEM_KERNEL_FLOOR=$v" -DCLAYDEM_PEERS_DIR="$peers" > /dev/null
  cmake --build "$tmp/b$v" -j "$(nproc)" --target claydem_peers_bench > "$tmp/build$v.log"
done
declare -A exe=([law]=$base)
for v in 1 2 3 4 5; do exe[floor$v]=$tmp/b$v/bench/claydem_peers_bench; done
{
  echo "# bench/kernel_floor.sh, $(date -u +%Y-%m-%dT%H:%M:%SZ), $(git -C "$root" describe --always --dirty)"
  echo "# $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), nproc $(nproc)"
  echo "## instructions per particle-step (cachegrind, AVX2 path, steps 300 -> 600)"
  for b in law floor1 floor2 floor3 floor4 floor5; do
    for s in 300 600; do
      valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$tmp/cg_${b}_$s.out" \
        "${exe[$b]}" --problem p3 --n 10000 --steps $s --threads 1 --vector-path avx2 \
        > "$tmp/cg_${b}_$s.log" 2>&1
      cg_annotate --show=Ir "$tmp/cg_${b}_$s.out" > "$tmp/cg_${b}_$s.txt"
    done
    python3 - "$b" "$tmp/cg_${b}_300.txt" "$tmp/cg_${b}_600.txt" <<'EOF'
import re, sys
name, a, b = sys.argv[1:4]
parts = [("pair kernel", "pair_groups"), ("gather", "gather_block"), ("memset (rep stosb bytes)", "memset"),
         ("leapfrog", "leapfrog_block"), ("integrate_share", "integrate_share"),
         ("walls", "wall_contact"), ("clusters", "step_clusters"), ("scatter", "floor_scatter")]
def read(path):
    total, by = 0, {}
    for line in open(path):
        m = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*)", line)
        if not m:
            continue
        n = int(m.group(1).replace(",", ""))
        if "PROGRAM TOTALS" in m.group(2):
            total = n
            continue
        for label, key in parts:
            if key in m.group(2):
                by[label] = by.get(label, 0) + n
    return total, by
(t0, b0), (t1, b1) = read(a), read(b)
ps = 300 * 10000
cells = [f"{label} {(b1.get(label, 0) - b0.get(label, 0)) / ps:.1f}" for label, _ in parts
         if b1.get(label, 0) - b0.get(label, 0) > 0]
print(f"{name}: total {(t1 - t0) / ps:.1f} | " + " | ".join(cells))
EOF
  done
  echo "## particle-steps/s (P3 10k, 800 steps, median of 5; builds alternated)"
  paths="avx2"
  grep -q avx512f /proc/cpuinfo && paths="avx512 avx2"
  for p in $paths; do
    for round in 1 2 3; do
      for b in law floor1 floor3 floor4 floor5; do
        r=$("${exe[$b]}" --problem p3 --n 10000 --steps 800 --reps 5 --threads 1 \
          --vector-path "$p" 2>&1 | grep median | sed 's/.*median loop *//')
        echo "$p $b round $round: $r"
      done
    done
  done
  if command -v lmp > /dev/null; then
    cp -r "$peers" "$tmp/peers"
    bash "$root/bench/peers_run.sh" lammps p3 10000 10000 1 "$tmp/peers" "$tmp/lmp" > /dev/null
    echo "## LAMMPS P3 10k, 1 process: $(grep 'Loop time' "$tmp/lmp.out")"
  fi
} | tee "$out"
echo "kernel_floor: $out"

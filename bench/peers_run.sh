#!/usr/bin/env bash
# Runs ONE peer code (LAMMPS, LIGGGHTS or YADE, the Debian 12 packages) on one of the peers'
# problems exactly as ../shared/peers/README.md section 1 does, under /usr/bin/time -v.
# bench/run_bench.sh calls it; it can also be used by hand:
#
#   bench/peers_run.sh CODE PROBLEM N STEPS PROCS DATA PREFIX
#   bench/peers_run.sh lammps p3 10000 10000 2 PEERS_COPY RUNS/lmp_p3_t2
#
#   CODE     lammps | liggghts | yade
#   PROBLEM  p1 | p2 | p3   (p2: LAMMPS lmp_p2.in = central harmonic bonds; YADE
#            yade_p2_nomoment.py = contact bonds without moment; LIGGGHTS has no P2)
#   N        particles (P2: ignored, always the 100 x 100 block = 10000)
#   STEPS    steps of the timed loop (YADE P2 times STEPS-1: its first step bonds)
#   PROCS    1 or more: MPI ranks for LAMMPS/LIGGGHTS (mpirun -np PROCS ... -var px PROCS,
#            the peers' PROCS x 1 grid; 1 = plain serial run), OpenMP threads for YADE (-j PROCS)
#   DATA     a WRITABLE copy of the peers folder with the state files prepared
#            (gen.py p1 N; gen.py data p3_N100000.xyr); the run's cwd
#   PREFIX   output path prefix: writes PREFIX.out (program output), PREFIX.time
#            (/usr/bin/time -v), PREFIX.meta (key=value lines: configuration, command, exit
#            status, /proc/stat before/after); bench/report.py parses the three.
#
# Environment: PEER_TIMEOUT (seconds, default 900), MPIRUN (default "mpirun", with
#   --allow-run-as-root added when running as root).
# Exit status: 0 the run finished; 3 skipped (this code has no such problem, or its executable
#   or /usr/bin/time is missing; a message says which); 1 the run failed or timed out.
set -euo pipefail
[ $# -eq 7 ] || { sed -n '2,26p' "$0"; exit 2; }
code=$1 prob=$2 n=$3 steps=$4 procs=$5 data=$6 prefix=$7
PEER_TIMEOUT=${PEER_TIMEOUT:-900}
MPIRUN=${MPIRUN:-mpirun}
if [ "$(id -u)" -eq 0 ]; then MPIRUN="$MPIRUN --allow-run-as-root"; fi
case "$prefix" in /*) ;; *) prefix=$PWD/$prefix ;; esac   # the run's cwd is $data

skip() { echo "peers_run: skip $code $prob: $*"; exit 3; }

# The command line, as in the peers' README section 1.
case "$code" in
  lammps | liggghts)
    exe=lmp; pre=lmp; [ "$code" = liggghts ] && { exe=liggghts; pre=lig; }
    case "$prob" in
      p1 | p3) args=(-in "${pre}_$prob.in" -var N "$n" -var steps "$steps") ;;
      p2) [ "$code" = lammps ] || skip "LIGGGHTS-PUBLIC has no bonded-particle model"
          args=(-in lmp_p2.in -var steps "$steps") ;;
      *) skip "unknown problem" ;;
    esac
    cmd=("$exe" "${args[@]}")
    if [ "$procs" -gt 1 ]; then
      command -v mpirun >/dev/null || skip "mpirun not installed (openmpi-bin)"
      # shellcheck disable=SC2206  # MPIRUN is a command plus options
      cmd=($MPIRUN -np "$procs" "$exe" "${args[@]}" -var px "$procs")
    fi
    cmd+=(-log none) ;;
  yade)
    exe=yade
    case "$prob" in
      p1 | p3) cmd=(yade -n -x -j "$procs" "yade_$prob.py" "$n" "$steps") ;;
      p2) cmd=(yade -n -x -j "$procs" yade_p2_nomoment.py "$steps") ;;
      *) skip "unknown problem" ;;
    esac ;;
  *) skip "unknown code (lammps | liggghts | yade)" ;;
esac
command -v "$exe" >/dev/null || skip "'$exe' not installed (scripts/setup.sh --peers)"
[ -x /usr/bin/time ] || skip "/usr/bin/time not installed (Debian package 'time')"

rm -f "$prefix.out" "$prefix.time" "$prefix.meta"
stat0=$(head -1 /proc/stat)
t0=$(date +%s.%N)
rc=0
(cd "$data" && timeout "$PEER_TIMEOUT" /usr/bin/time -v -o "$prefix.time" "${cmd[@]}") \
  >"$prefix.out" 2>&1 || rc=$?
t1=$(date +%s.%N)
stat1=$(head -1 /proc/stat)
{
  echo "code=$code"; echo "problem=$prob"; echo "n=$n"; echo "steps=$steps"
  echo "procs=$procs"; echo "rc=$rc"; echo "start=$t0"; echo "end=$t1"
  echo "clk_tck=$(getconf CLK_TCK)"; echo "stat_before=$stat0"; echo "stat_after=$stat1"
  echo "cmd=${cmd[*]}"
} >"$prefix.meta"
if [ "$rc" -ne 0 ]; then
  [ "$rc" -eq 124 ] && echo "peers_run: $code $prob timed out after $PEER_TIMEOUT s" \
                    || echo "peers_run: $code $prob exited with status $rc (see $prefix.out)"
  exit 1
fi
exit 0

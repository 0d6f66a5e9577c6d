#!/usr/bin/env bash
# Installs every Debian 12 package claydem needs to build, test and benchmark.
# Run as root on a bare machine (CI does); a no-op when everything is present.
#   scripts/setup.sh           # build, test and benchmark claydem (what CI runs)
#   scripts/setup.sh --peers   # also the peer codes bench/run_bench.sh runs and compares with:
#                              # LAMMPS, LIGGGHTS, YADE, mpirun and /usr/bin/time
set -euo pipefail
PKGS=(g++ cmake ninja-build pkg-config
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libcairo2-dev libpng-dev
      libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev libeigen3-dev libqhull-dev python3
      python3-matplotlib python3-numpy
      clang libclang-rt-14-dev libomp-dev   # the libFuzzer target (scripts/fuzz.sh)
      clang-format                          # scripts/check_format.sh
      libopenmpi-dev openmpi-bin            # mpirun -np N claydem calibrate
      pybind11-dev python3-dev python3-pytest python3-vtk9)  # Python module, its tests, VTK checks
for arg in "$@"; do
  case "$arg" in
    --peers) PKGS+=(lammps liggghts yade openmpi-bin time) ;;
    *) echo "setup: unknown argument '$arg' (usage: scripts/setup.sh [--peers])"; exit 2 ;;
  esac
done
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

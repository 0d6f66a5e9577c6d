#!/usr/bin/env bash
# Installs every Debian 12 package claydem needs to build, test, benchmark and package.
# Run as root on a bare machine (CI does); a no-op when everything is present.
#   scripts/setup.sh           # build, test and benchmark claydem (what CI runs)
#   scripts/setup.sh --peers   # also the peer codes bench/run_bench.sh runs and compares with:
#                              # LAMMPS, LIGGGHTS, YADE, mpirun and /usr/bin/time
# It never removes a package: the installation is simulated first (apt-get install -s); an
# optional package that would remove one (python3-vtk9 conflicts with python3-paraview) is
# skipped with a message, and a required one that would stops setup before anything changes.
set -euo pipefail
PKGS=(g++ cmake ninja-build pkg-config
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libcairo2-dev libpng-dev
      libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev libeigen3-dev libqhull-dev python3
      python3-matplotlib python3-numpy
      clang libclang-rt-14-dev libomp-dev   # the libFuzzer target (scripts/fuzz.sh)
      clang-format                          # scripts/check_format.sh
      libopenmpi-dev openmpi-bin            # mpirun -np N claydem calibrate
      dpkg-dev                              # cpack -G DEB: dpkg-shlibdeps, the package's Depends
      chromium                              # report.html drawn in a headless browser (tests)
      pybind11-dev python3-dev python3-pytest python3-vtk9)  # Python module, its tests, VTK checks
# Packages setup may go without: what each one is for, said when it is skipped.
declare -A OPTIONAL=(
  [python3-vtk9]="The VTK read-back test (tests/python/test_vtk.py, in ctest's \
python_module_and_examples) needs it and is skipped without it"
)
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
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
APT_OPTS=(-y -qq --no-install-recommends)
# The packages that installing "$@" would remove (apt-get's simulation, "Remv NAME [VERSION]").
removals() {
  local out
  if ! out=$(apt-get install -s "${APT_OPTS[@]}" "$@" 2>&1); then
    echo "$out" >&2
    echo "setup: apt-get cannot install $* (above)" >&2
    exit 1
  fi
  awk '$1 == "Remv" { print $2 }' <<< "$out" | sort -u | tr '\n' ' ' | sed 's/ $//'
}
$SUDO apt-get update -qq
gone=$(removals "${missing[@]}")
if [ -n "$gone" ]; then
  # which of the missing packages removes what
  keep=()
  refused=0
  for p in "${missing[@]}"; do
    gone=$(removals "$p")
    if [ -z "$gone" ]; then
      keep+=("$p")
    elif [ -n "${OPTIONAL[$p]+set}" ]; then
      echo "setup: not installing $p: it would remove $gone. ${OPTIONAL[$p]};" \
           "install $p yourself if you accept removing $gone"
    else
      echo "setup: installing $p would remove $gone; setup removes nothing (install $p yourself" \
           "if you accept that)" >&2
      refused=1
    fi
  done
  [ "$refused" -eq 0 ] || exit 1
  missing=("${keep[@]}")
  [ ${#missing[@]} -eq 0 ] && exit 0
  gone=$(removals "${missing[@]}")
  if [ -n "$gone" ]; then
    echo "setup: together, ${missing[*]} would remove $gone; setup removes nothing" >&2
    exit 1
  fi
fi
echo "setup: installing ${missing[*]}"
# --no-remove: apt-get stops rather than remove a package, should the simulation have missed one
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install "${APT_OPTS[@]}" --no-remove "${missing[@]}"

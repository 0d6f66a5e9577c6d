#!/usr/bin/env bash
# The installed claydem works on its own: `cmake --install` of a build folder into a scratch
# prefix, then, from a fresh temporary folder, the installed program checks and runs shipped
# scenarios by their installed paths and Python imports the installed module.
#   tests/install/install_test.sh BUILD_DIR PREFIX [PYTHON] [CMAKE]
# PREFIX is emptied first. PYTHON defaults to /usr/bin/python3 (Debian's, the module's own),
# CMAKE to cmake.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD_DIR PREFIX [PYTHON] [CMAKE]" >&2
  exit 2
fi
build=$(realpath "$1")
prefix=$(realpath -m "$2")
python=${3:-/usr/bin/python3}
cmake=${4:-cmake}
fail() {
  echo "install test FAILED: $*" >&2
  exit 1
}
step() { echo "== $*"; }

step "cmake --install $build --prefix $prefix"
rm -rf "$prefix"
log=$(mktemp)
if ! env -u DESTDIR "$cmake" --install "$build" --prefix "$prefix" > "$log" 2>&1; then
  cat "$log" >&2
  rm -f "$log"
  fail "cmake --install into $prefix did not succeed (output above)"
fi
echo "$(grep -c 'Installing:' "$log" || true) files installed"
rm -f "$log"

step "installed layout"
bin="$prefix/bin/claydem"
share="$prefix/share/claydem"
pydir="$prefix/lib/python3/dist-packages"
[ -x "$bin" ] || fail "no executable $bin"
[ -f "$share/scenarios/demo.toml" ] || fail "no $share/scenarios/demo.toml (the scenarios)"
for d in scenarios/paper scenarios/calibration scenarios/studies docs docs/img; do
  [ -d "$share/$d" ] || fail "no folder $share/$d"
done
[ -f "$share/docs/user_guide.md" ] || fail "no $share/docs/user_guide.md (the documentation)"
shopt -s nullglob
mods=("$pydir"/claydem*.so)
shopt -u nullglob
[ ${#mods[@]} -eq 1 ] || fail "expected one Python module $pydir/claydem*.so, found ${#mods[@]}"
# the files a shipped scenario names relative to itself (scenario = "../cover_plate.toml",
# reference_curves = ["field.csv"]): every quoted .toml or .csv name outside comments
n=0
while IFS= read -r f; do
  while IFS= read -r rel; do
    case "$rel" in
      /*) fail "$f names the absolute path $rel, which an installed tree cannot ship" ;;
    esac
    [ -f "$(dirname "$f")/$rel" ] ||
      fail "$f names $rel, which is not installed beside it ($(dirname "$f")/$rel)"
    n=$((n + 1))
  done < <(sed 's/#.*//' "$f" | grep -o '"[^"]*\.\(toml\|csv\)"' | tr -d '"' || true)
done < <(find "$share/scenarios" -name '*.toml')
echo "$n files named by the installed scenarios are installed beside them"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

step "claydem check on installed scenarios (from $work)"
for s in demo.toml paper/clay_table4.toml cover_trough_small.toml; do
  "$bin" check "$share/scenarios/$s" > check.log 2>&1 ||
    { cat check.log >&2; fail "installed claydem check $share/scenarios/$s (output above)"; }
done

step "claydem run of the installed scenarios/demo.toml"
t0=$(date +%s.%N)
"$bin" run "$share/scenarios/demo.toml" --out "$work/demo" --threads 1 --quiet > run.log 2>&1 ||
  { cat run.log >&2; fail "installed claydem run $share/scenarios/demo.toml (output above)"; }
t1=$(date +%s.%N)
echo "demo run: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s"
[ -s "$work/demo/summary.json" ] || fail "the demo run wrote no $work/demo/summary.json"

step "import claydem with $python, PYTHONPATH=$pydir"
file=$(env -u PYTHONHOME PYTHONPATH="$pydir" "$python" -c "import claydem; print(claydem.__file__)") ||
  fail "$python could not import claydem from $pydir"
file=$(realpath "$file")
case "$file" in
  "$prefix"/*) echo "claydem module: $file" ;;
  *) fail "import claydem found $file, not the installed module under $prefix" ;;
esac
echo "install test passed"

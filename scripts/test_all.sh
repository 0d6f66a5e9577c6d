#!/usr/bin/env bash
# Every test from a bare machine: install packages, check the formatting, build Release and
# run all tests,
# then build with address + undefined-behaviour sanitizers and run the unit tests again,
# then fuzz the scenario reader for 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
echo "== Formatting (.clang-format)"
bash scripts/check_format.sh
echo "== Release build and tests"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"
echo "== Sanitizer build (address + undefined): the unit and command-line tests"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLAYDEM_SANITIZE=ON > /dev/null
cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp \
  UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -L "unit|cli"
echo "== Fuzzing the scenario reader (libFuzzer, 30 s; longer: bash scripts/fuzz.sh 600)"
bash scripts/fuzz.sh 30
echo "== all tests passed"

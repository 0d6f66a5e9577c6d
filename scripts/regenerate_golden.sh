#!/usr/bin/env bash
# Rewrites tests/golden/state_hashes.csv with the state hashes the current build gives (each
# case run with 1 thread, and checked equal with 2). Only for a change meant to move the
# physics: commit the table on its own, saying why the bits moved.
#   bash scripts/regenerate_golden.sh [BUILD_DIR]   (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" -j "$(nproc)"
CLAYDEM_GOLDEN_REGENERATE=1 "$build/tests/claydem_integration_tests" --gtest_filter='Shipped/Golden.*'
git --no-pager diff --stat -- tests/golden/state_hashes.csv

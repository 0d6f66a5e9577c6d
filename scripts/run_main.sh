#!/usr/bin/env bash
# The main job from a bare machine: install packages, build (Release), run the built-in
# scenario. Results land in results/demo/ (summary.json, history.csv, events.csv,
# particles_final.csv, final.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build --target claydem
./build/claydem run "$@"

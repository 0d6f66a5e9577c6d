#!/usr/bin/env bash
# The main job from a bare machine: install packages, build (Release: the program and the
# Python module, build/python/, for docs/python.md and examples/), run the built-in
# scenario (scenarios/cap_cover.toml, the bursting test). Results land in results/cap_cover/
# (report.txt, summary.json, load_displacement.png, first_crack.png, final.png, frames/,
# history.csv, events.csv, cracks.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build --target claydem claydem_python
./build/claydem run "$@"

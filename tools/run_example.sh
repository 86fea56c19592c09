#!/usr/bin/env bash
# Builds hdisim (Release) and runs the main job on the bundled tfc3 example; outputs go to out/tfc3.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
./build/release/apps/hdi geometry examples/tfc3/rail.dat --out out/tfc3
# The main job: the flying attitude of tfc3 as shipped (193 x 193 adaptive grid), results and pictures in out/tfc3.
./build/release/apps/hdi fly examples/tfc3 --out out/tfc3

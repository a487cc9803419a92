#!/usr/bin/env bash
# The main job: set up, build, and run vkspline on the bundled showcase track.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
mkdir -p out
./build/release/vkspline sample tracks/showcase.json --per-segment 16 \
  --out out/showcase.csv --svg out/showcase.svg
./build/release/vkspline check tracks/showcase.json
echo
echo "samples: $(pwd)/out/showcase.csv"
echo "picture: $(pwd)/out/showcase.svg"

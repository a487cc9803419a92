#!/usr/bin/env bash
# The main job: set up, build, sample the bundled showcase track with the CLI, then ride it
# with the roller-coaster demo, off screen: numbered PNG frames through the loop and a
# picture of the whole ride, and where they went.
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
echo

# The ride: 2 s (60 frames at 30 per ride-second) from the bottom of the first drop through
# the vertical loop, then the whole ride from outside (the orbit camera). --headless keeps
# it off screen even where a display exists (leave it out for the window).
rm -rf out/frames
./build/release/vkspline_coaster tracks/showcase.json --headless --start 135 --frames 60 \
  --record out/frames
./build/release/vkspline_coaster tracks/showcase.json --headless --camera orbit \
  --screenshot out/coaster.png

#!/usr/bin/env bash
# Sets up, builds and runs every test: the formatting check, the release build (core, CLI, GPU on lavapipe with the
# validation layer), then the core and CLI tests again under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
# Every C++ file as .clang-format has it (setup.sh, run by build.sh, installs clang-format).
bash scripts/check_format.sh
ctest --preset release -j2

if [[ "${VKSPLINE_SKIP_SANITIZERS:-0}" != 1 ]]; then
  # The sanitizer build leaves out the GPU backend: the Vulkan driver is not ours to sanitize.
  cmake --preset asan -DVKSPLINE_BUILD_GPU=OFF -DVKSPLINE_BUILD_BENCH=OFF >/dev/null
  cmake --build --preset asan
  ctest --preset asan -j2
fi

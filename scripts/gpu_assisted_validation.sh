#!/usr/bin/env bash
# The GPU suites (gpu_tests, coaster_tests) once more, under the Khronos validation layer with
# GPU-assisted validation (the layer instruments every shader to check buffer bounds and
# descriptors on the device) and the best-practices checks, on top of the synchronization
# validation they always run with. As in the ordinary run, any message fails a test
# (tests/gpu/gpu_fixture.cpp).
#
#   bash scripts/gpu_assisted_validation.sh [BUILD_DIR] [GTEST_FILTER]
#
# BUILD_DIR defaults to build/release (built here if missing). GTEST_FILTER defaults to every
# test but those listed in $slow below; '*' runs them all. Not part of scripts/test.sh or CI:
# instrumented shaders on lavapipe run tens of times slower: about 35 minutes for both suites
# on the shared 2-core machine (docs/LAVAPIPE.md, "Validation"). Exits with the suites' status;
# prints every distinct message ID it saw.
#
# How it is switched on: validation layer 1.3.239 (Debian 12) predates VK_EXT_layer_settings,
# but reads VK_LAYER_ENABLES (':'-separated) at vkCreateInstance and adds those features to the
# ones the engine's VkValidationFeaturesEXT asks for; VK_LAYER_MESSAGE_ID_FILTER drops the
# messages listed below. Nothing in the engine changes for this run.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
filter_arg=${2:-}

# Advice of the best-practices check that does not apply, each with the reason. A message not
# listed here fails the run: fix it, or add it here with its reason.
filtered=(
  # VK_EXT_debug_utils is enabled only with validation, for the messenger that fails the tests.
  UNASSIGNED-BestPractices-vkCreateInstance-specialuse-extension-debugging
  # Each CommandBuffer resets itself while others from the same pool may be in flight (the
  # chunk streams keep two): resetting the whole pool instead would reset those too.
  UNASSIGNED-BestPractices-vkCreateCommandPool-command-buffer-reset
  # One dedicated allocation per buffer is the documented design (gpu/buffer.hpp); a call holds
  # a few dozen at most, far below maxMemoryAllocationCount. Sub-allocation is a design change
  # (memory.cpp), noted in docs/LAVAPIPE.md, not a fault of this run.
  UNASSIGNED-BestPractices-vkAllocateMemory-small-allocation
  UNASSIGNED-BestPractices-vkBindMemory-small-dedicated-allocation
)

# Left out of the default run for time: 42 scenes (14 course tracks, 3 bases) took 26 minutes
# under GPU-AV, longer than all the rest; each scene's pipelines are instrumented anew, and the
# other CoasterTest cases build and draw the same pipelines. It passed silent (2026-12).
slow=(
  CoasterTest.every_course_track_renders_with_three_bases
)

if [[ ! -x $build/tests/gpu/gpu_tests ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
  nice cmake --build "$build" -j2 --target gpu_tests coaster_tests
fi
if [[ -z $filter_arg ]]; then
  filter_arg="*-$(IFS=:; echo "${slow[*]}")"
fi

export VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT:VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_EXT:VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT
VK_LAYER_MESSAGE_ID_FILTER=$(IFS=:; echo "${filtered[*]}")
export VK_LAYER_MESSAGE_ID_FILTER
# Every occurrence, not the first 10 of each ID, so that each test sees its own messages.
export VK_LAYER_DUPLICATE_MESSAGE_LIMIT=0
# A missing device fails instead of skipping.
export CI=true

status=0
start=$SECONDS
logs=()
for suite in gpu_tests coaster_tests; do
  binary=$(find "$build/tests" -name "$suite" -type f -perm -u+x | head -1)
  [[ -n $binary ]] || continue
  log=$build/gpu_assisted_validation.$suite.log
  logs+=("$log")
  echo "== $suite --gtest_filter='$filter_arg' (log: $log)"
  suite_start=$SECONDS
  (cd "$(dirname "$binary")" && nice "./$suite" --gtest_filter="$filter_arg") >"$log" 2>&1 ||
    status=$?
  grep -E '^\[  (PASSED|SKIPPED|FAILED) +\]|^\[==========\] [0-9]+ tests? ' "$log" | grep -v ', listed below' || true
  echo "   $((SECONDS - suite_start)) s"
done
echo
# GpuAssistedValidation.reports_a_shader_write_past_the_end_of_its_buffer provokes one error on
# purpose (proof that GPU-AV is on); every other message failed a test.
echo "message IDs seen (count, ID):"
grep -ohE '^vulkan validation: (warning|error) \[[^]]*\]' "${logs[@]}" | sed 's/^vulkan validation: /  /' |
  sort | uniq -c | sort -rn || true
echo "GPU-assisted validation run: $((SECONDS - start)) s, exit $status"
exit $status

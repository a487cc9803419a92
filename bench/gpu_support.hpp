// What the GPU benchmark files share: the one context and evaluator (gpu_paths.cpp owns
// them), the timing helpers, and the memory counters of a GPU run.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "gpu/detail/timing.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/evaluator.hpp"
#include "vkspline/gpu/subdivider.hpp"

namespace vks::bench {

// Valid between a successful start_gpu() and stop_gpu().
gpu::Context& gpu_context();
gpu::Evaluator& gpu_evaluator();
// True after a successful start_gpu().
bool gpu_started();

inline double ns_of(const gpu::detail::GpuTime& t) {
  return t.ns();
}

double median(std::vector<double> values);

// Called by stop_gpu(): destroys the adaptive paths' GPU objects before the context.
void stop_gpu_adaptive();

}  // namespace vks::bench

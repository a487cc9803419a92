// The SPIR-V of shaders/*.comp, embedded at build time (cmake/VksEmbedShaders.cmake).
#pragma once

#include <cstdint>
#include <span>

namespace vks::gpu {

std::span<const std::uint32_t> evaluate_spirv();
std::span<const std::uint32_t> natural_tangents_spirv();
std::span<const std::uint32_t> write_only_spirv();

}  // namespace vks::gpu

// The subdivision modes as the GPU passes number them (spline_layout.h, VKS_SUBDIVIDE_*): one
// table for the compute subdivider and the tessellator, from which the pipeline arrays are
// sized. Internal to engine/gpu.
#pragma once

#include <array>
#include <cstdint>

#include "core/subdivision.hpp"
#include "spline_layout.h"

namespace vks::gpu {

struct ModeInfo {
  SubdivisionMode mode;
  std::uint32_t code;  // VKS_SUBDIVIDE_*
  bool bounded;        // count -> scan -> emit (else breadth-first recursion)
};

inline constexpr std::array kSubdivisionModes = {
    ModeInfo{SubdivisionMode::Recursive, VKS_SUBDIVIDE_RECURSIVE, false},
    ModeInfo{SubdivisionMode::MaxLength, VKS_SUBDIVIDE_MAX_LENGTH, true},
    ModeInfo{SubdivisionMode::Flatness, VKS_SUBDIVIDE_FLATNESS, true},
    ModeInfo{SubdivisionMode::ScreenFlatness, VKS_SUBDIVIDE_SCREEN_FLATNESS, true},
};
static_assert(kSubdivisionModes.size() == VKS_SUBDIVIDE_MODE_COUNT);

// Each code is its index in the table, so a code indexes arrays sized by the table.
constexpr bool codes_are_indices() {
  for (std::size_t i = 0; i < kSubdivisionModes.size(); ++i) {
    if (kSubdivisionModes[i].code != i) return false;
  }
  return true;
}
static_assert(codes_are_indices());

// The table's entry for `mode`; throws Error(BadInput) for a value that is none of the modes.
const ModeInfo& mode_info(SubdivisionMode mode);

}  // namespace vks::gpu

// The subdivision modes as the GPU passes number them (spline_layout.h, VKS_SUBDIVIDE_*): one
// table for the compute subdivider and the tessellator, from which the pipeline arrays are
// sized. Internal to engine/gpu.
#pragma once

#include <array>
#include <cstdint>
#include <glm/mat4x4.hpp>

#include "vkspline/core/subdivision.hpp"
#include "vkspline/core/vec.hpp"
#include "vkspline/shaders/spline_layout.h"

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

// The table lists the core's modes in their order (so a new SubdivisionMode, once in
// kAllSubdivisionModes, fails here until it has a row, a VKS_SUBDIVIDE_* code and a count).
constexpr bool table_lists_every_mode() {
  if (kSubdivisionModes.size() != kAllSubdivisionModes.size()) return false;
  for (std::size_t i = 0; i < kSubdivisionModes.size(); ++i) {
    if (kSubdivisionModes[i].mode != kAllSubdivisionModes[i]) return false;
  }
  return true;
}
static_assert(table_lists_every_mode(),
              "kSubdivisionModes needs one row per vks::kAllSubdivisionModes, in its order");

// The table's entry for `mode`; throws Error(BadInput) for a value that is none of the modes.
const ModeInfo& mode_info(SubdivisionMode mode);

// A mode's parameters in the float32 the passes compute in, for the subdivider's and the
// tessellator's parameter blocks alike (so both count alike); the ones the mode does not use
// keep these defaults, which no pass of that mode reads.
struct ModeParams {
  std::uint32_t code = 0;           // VKS_SUBDIVIDE_*
  float line_length = 1.0f;         // Recursive, MaxLength: L (curve units)
  float tolerance = 1.0f;           // Flatness: T (curve units); ScreenFlatness: T (pixels)
  float fallback_tolerance = 1.0f;  // ScreenFlatness: object-space T where not in front
  float half_width = 1.0f;          // ScreenFlatness: half the viewport (pixels)
  float half_height = 1.0f;
  float min_w = 0.0f;               // ScreenFlatness: in front means every clip w > min_w
  glm::mat4 view_projection{1.0f};  // ScreenFlatness: the camera
};

// `origin`: the source's (CurveSource::origin), which the passes' positions are relative to:
// ScreenFlatness's camera becomes relative_to_origin(view_projection, origin), composed in
// double and rounded once. Throws Error(BadInput) for an unknown mode or a value float32
// cannot hold (a length or tolerance that rounds to 0 or infinity, a non-finite camera). Call
// vks::validate first: it refuses what the CPU reference refuses, with the same messages.
ModeParams mode_params(const SubdivisionOptions& options, const Vec3& origin);

// Copies `m` into a parameter block (layout::SubdivideParams or layout::TessParams: the same
// field names).
template <typename Params>
void write_mode_params(Params& out, const ModeParams& m) {
  out.mode = m.code;
  out.line_length = m.line_length;
  out.tolerance = m.tolerance;
  out.fallback_tolerance = m.fallback_tolerance;
  out.half_width = m.half_width;
  out.half_height = m.half_height;
  out.min_w = m.min_w;
  out.screen_view_projection = m.view_projection;
}

}  // namespace vks::gpu

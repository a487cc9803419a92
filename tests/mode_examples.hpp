// One valid set of options per subdivision mode, for the tests that sweep every mode
// (vks::kAllSubdivisionModes, gpu::kSubdivisionModes): a few lines per segment on a curve
// about `extent` across. The switch has no default, so a new mode does not compile in the
// tests until it has its example here. Header-only: core_tests and gpu_tests both include it.
#pragma once

#include "screen_geometry.hpp"
#include "vkspline/core/subdivision.hpp"

namespace vks::testing {

inline SubdivisionOptions example_options(SubdivisionMode mode, double extent) {
  SubdivisionOptions options;
  options.mode = mode;
  switch (mode) {
    case SubdivisionMode::Recursive:
    case SubdivisionMode::MaxLength:
      options.length = 0.1 * extent;
      break;
    case SubdivisionMode::Flatness:
      options.tolerance = 1e-3 * extent;
      break;
    case SubdivisionMode::ScreenFlatness:
      options.tolerance = 0.5;  // pixels
      options.screen = perspective_camera(6.0 * extent, 1280, 720);
      options.screen.fallback_tolerance = 1e-3 * extent;
      break;
  }
  return options;
}

// What a bounded mode promises of every line it emits, for the checks of its output
// (tests/gpu/subdivision_comparison.cpp, tests/gpu/tess_capture_check.cpp). No default: a new
// mode says which it keeps, or that it keeps none.
enum class Guarantee {
  None,                  // nothing to check (Recursive's output is compared as a set of u)
  ChordAtMostLength,     // MaxLength: |chord| <= length
  CurveWithinTolerance,  // Flatness; ScreenFlatness (pixels where in front, else its fallback)
};
inline Guarantee guarantee_of(SubdivisionMode mode) {
  switch (mode) {
    case SubdivisionMode::MaxLength:
      return Guarantee::ChordAtMostLength;
    case SubdivisionMode::Flatness:
    case SubdivisionMode::ScreenFlatness:
      return Guarantee::CurveWithinTolerance;
    case SubdivisionMode::Recursive:
      return Guarantee::None;
  }
  return Guarantee::None;
}

// "Recursive", "MaxLength", ...: the enumerator's own spelling, as the docs name the modes.
inline const char* mode_spelling(SubdivisionMode mode) {
  switch (mode) {
    case SubdivisionMode::Recursive:
      return "Recursive";
    case SubdivisionMode::MaxLength:
      return "MaxLength";
    case SubdivisionMode::Flatness:
      return "Flatness";
    case SubdivisionMode::ScreenFlatness:
      return "ScreenFlatness";
  }
  return "?";
}

}  // namespace vks::testing

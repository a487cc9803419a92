// The checks of a gpu::Tessellator curve capture (capture_curve): every vertex the
// tessellator produced within the float32 bound of error_bound.hpp at the u it used, the
// counts against the CPU reference's (one off only where float rounding of the measure can
// explain it), bitwise shared ends between neighbouring segments, and each mode's chord
// guarantee measured densely with the reference. Plus the small helpers the tessellator tests
// share (captured floats as Vec3, bitwise equality, the point counts a basis accepts).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/gpu/tessellator.hpp"

namespace vks::gpu_test {

Vec3 vec_of(const float (&v)[3]);
bool same_bits(const float (&a)[3], const float (&b)[3]);
std::string describe(const Vec3& v);
double max_coordinate(const Vec3& v);
// The smallest count >= n that the basis accepts.
std::size_t valid_count(BasisType basis, std::size_t n, bool closed);

// What checking one capture found.
struct CaptureReport {
  std::uint64_t vertices = 0;
  std::uint64_t violations = 0;  // vertices outside their bound, unwritten, misplaced
  std::string first_violation;
  double position_units = 0.0;  // worst error in units of its bound
  double derivative_units = 0.0;
  std::uint64_t count_differences = 0;   // segments whose count differs from the CPU's
  std::uint64_t unexplained_counts = 0;  // ... by more than float rounding can explain
  std::uint64_t cracks = 0;              // neighbours whose shared end differs in any bit
  double worst_chord_ratio = 0.0;        // MaxLength: chord / L
  double worst_deviation_ratio = 0.0;    // Flatness modes: distance from the chord / T
  std::uint32_t most_lines = 0;

  void violation(const std::string& text) {
    if (violations++ == 0) first_violation = text;
  }
  void merge(const CaptureReport& other) {
    vertices += other.vertices;
    if (violations == 0 && other.violations > 0) first_violation = other.first_violation;
    violations += other.violations;
    position_units = std::max(position_units, other.position_units);
    derivative_units = std::max(derivative_units, other.derivative_units);
    count_differences += other.count_differences;
    unexplained_counts += other.unexplained_counts;
    cracks += other.cracks;
    worst_chord_ratio = std::max(worst_chord_ratio, other.worst_chord_ratio);
    worst_deviation_ratio = std::max(worst_deviation_ratio, other.worst_deviation_ratio);
    most_lines = std::max(most_lines, other.most_lines);
  }
  std::string summary() const;
};

// Every check of a curve capture: completeness and order, the float32 bound at the captured
// u, the counts against the CPU's, bitwise shared ends, and the mode's chord guarantee
// measured densely with the reference.
CaptureReport check_capture(const Spline& spline, const gpu::CurveCapture& capture,
                            const SubdivisionOptions& options, const std::string& label);

}  // namespace vks::gpu_test

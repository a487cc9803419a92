// Adaptive subdivision of a curve into a polyline: the CPU reference of the three modes.
//
// Each mode decides, per segment, the break points u_0 = 0 < u_1 < ... < u_n-1 < 1; the
// polyline visits them segment after segment, and an open curve ends with the last
// segment's u = 1. The GPU path (engine/gpu) computes the same counts and u values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/reference.hpp"
#include "core/vec.hpp"

namespace vks {

enum class SubdivisionMode {
  // The classic algorithm: split [u0, u1] at its midpoint while the end points are farther
  // apart than the length, up to max_depth levels. Known flaw: it only looks at the end
  // points, so a loop whose ends coincide is drawn as one line.
  Recursive,
  // Every chord at most `length`, guaranteed, with about arc length / length lines.
  MaxLength,
  // Every chord within `tolerance` of the curve, guaranteed (Wang's formula).
  Flatness,
};

struct SubdivisionOptions {
  SubdivisionMode mode = SubdivisionMode::MaxLength;
  double length = 1.0;      // Recursive and MaxLength: the maximum line length (curve units)
  double tolerance = 0.01;  // Flatness: the maximum distance of the curve from a chord
  std::uint32_t max_depth = 20;  // Recursive: levels of splitting at most (2^depth lines)
  // The most vertices one call may produce; more is an error raised before allocating.
  std::uint64_t max_vertices = std::uint64_t{1} << 28;
};

struct SubdivisionVertex {
  std::uint32_t segment = 0;
  double u = 0.0;
  Vec3 position{0.0};
};

struct Subdivision {
  std::vector<SubdivisionVertex> vertices;
  std::vector<std::uint32_t> counts;  // lines per segment (not counting the final u = 1)
  // Recursive only: segments where the depth limit stopped a split that the test asked for.
  std::size_t segments_at_depth_limit = 0;
};

// Throws std::invalid_argument for a length or tolerance that is zero, negative or not
// finite, and std::length_error when the result would exceed max_vertices.
Subdivision subdivide(const ReferenceEvaluator& curve, bool closed,
                      const SubdivisionOptions& options);

// --- The closed-form bounds, per segment, on the segment's Bezier points b0..b3 ---

// Sub-intervals of the piecewise-constant speed bound used by MaxLength.
inline constexpr int kSpeedBoundPieces = 8;

// The speed bounds s_m >= |p'(u)| for u in [m/K, (m+1)/K], m = 0..K-1: the largest norm of
// the control points of the hodograph restricted to that piece (a quadratic Bezier whose
// convex hull contains it).
std::array<double, kSpeedBoundPieces> speed_bounds(const Segment& bezier);

// MaxLength: with S(u) the integral of the piecewise-constant bound, S(1) >= arc length, and
// for any a < b the chord |p(b) - p(a)| <= arc(a, b) <= S(b) - S(a). n = max(1, ceil(S(1)/L))
// lines with break points u_i = S^-1(i S(1) / n) therefore have every chord <= L.
std::uint32_t max_length_count(const Segment& bezier, double length);
double max_length_break(const std::array<double, kSpeedBoundPieces>& bounds, std::uint32_t n,
                        std::uint32_t i);

// Flatness (Wang 1984): n = max(1, ceil(sqrt(3/4 max_i |b_i+2 - 2 b_i+1 + b_i| / T))) uniform
// steps keep the curve within T of every chord.
std::uint32_t flatness_count(const Segment& bezier, double tolerance);

}  // namespace vks

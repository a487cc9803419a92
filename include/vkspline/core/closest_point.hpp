// The nearest point of a curve to a query point, in double: the CPU reference of
// gpu::ClosestPoints, and its closed forms (a straight segment, a circle).
//
// The curve is its rational Bezier pieces (core/nurbs.hpp: bezier_pieces for a NURBS,
// polynomial_pieces for cubic segments), weights > 0; segment k is piece k at its own
// parameter u in [0, 1]. A closed curve's pieces include the closing one, so no closed flag
// is needed.
//
// Method: best-first branch and bound over (segment, u-interval). The lower bound of an
// interval is the distance from q to the hull box of its sub-piece (curve_bounds.hpp: the
// Cartesian control points of a rational piece with positive weights contain it), which
// never exceeds the distance to any point of it; the upper bound is the distance to the
// sub-piece at its midpoint. The interval of the least lower bound is halved (de Casteljau at
// 1/2) until that least lower bound is >= best - tolerance; then no point of the curve is
// nearer than best - tolerance. The best is polished by Newton's method on
// (C(u) - q) . C'(u) = 0, each step clamped to the best interval's neighbours and kept only if
// it brings the point nearer. The reported point is C(u) evaluated at the reported u
// (rational_de_casteljau), its distance |C(u) - q|:
//
//     true minimum <= distance <= true minimum + tolerance
//
// (to the double rounding of the distances, a few ulp of their size). Every segment's hull
// box is looked at (no tree: this is the exhaustive reference); the work then grows with the
// number of segments whose box comes within best + tolerance of q, and with
// log2(size / tolerance) halvings in each.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

struct ClosestPoint {
  std::size_t segment = 0;  // the piece
  double u = 0.0;           // its own parameter in [0, 1]
  Vec3 point{0.0};          // C(u)
  double distance = 0.0;    // |point - q|
};

struct ClosestPointOptions {
  // Absolute, in the curve's units, > 0 and finite: the reported distance exceeds the true
  // minimum by at most this much.
  double tolerance = 1e-9;
};

// Counts over one search, for the benchmark and the tests.
struct ClosestPointStats {
  std::uint64_t segments_examined = 0;  // segments at least one interval of which was halved
  std::uint64_t intervals = 0;          // intervals taken off the queue
};

// The nearest point of the curve to q. Throws Error(BadInput) for no pieces, a non-finite q
// or a tolerance that is not finite and > 0.
ClosestPoint closest_point(std::span<const BezierPiece> pieces, const Vec3& q,
                           const ClosestPointOptions& options = {},
                           ClosestPointStats* stats = nullptr);

// closest_point for each query, in order (the segments' hull boxes computed once).
std::vector<ClosestPoint> closest_points(std::span<const BezierPiece> pieces,
                                         std::span<const Vec3> queries,
                                         const ClosestPointOptions& options = {},
                                         ClosestPointStats* stats = nullptr);

// ---- Closed forms -------------------------------------------------------------------------

// The nearest point of the straight segment [a, b] to q: a + t (b - a) with
// t = clamp((q - a).(b - a) / |b - a|^2, 0, 1) (t = 0 when a = b). u is t.
ClosestPoint closest_point_on_segment(const Vec3& a, const Vec3& b, const Vec3& q);

// The distance from q to the circle of radius r about c in the plane with unit normal n:
// with dz = (q - c).n and rho = |q - c - dz n| (the distance from the axis),
// sqrt(dz^2 + (rho - r)^2), which is |r - |q - c|| for q in the plane. point: the nearest
// point c + r (q - c - dz n) / rho; on the axis (rho = 0) every point is nearest and point is
// c + r e for some unit e perpendicular to n. u and segment are 0.
ClosestPoint closest_point_on_circle(const Vec3& c, const Vec3& n, double r, const Vec3& q);

}  // namespace vks

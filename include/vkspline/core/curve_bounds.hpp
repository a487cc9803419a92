// Axis-aligned boxes of curves given as rational Bezier pieces (core/nurbs.hpp: bezier_pieces,
// polynomial_pieces), in double: the hull box of a piece (the box of its Cartesian control
// points) and the tight box (the box of the curve itself: its values at the ends and at the
// roots of dx/du, dy/du, dz/du inside the piece). The CPU reference of gpu::CurveBounds.
//
// Hull box. With weights w_j > 0 a rational piece C(u) = sum B_j(u) w_j P_j / sum B_j(u) w_j,
// P_j = Q_j.xyz / Q_j.w, is a convex combination of the P_j (the coefficients
// B_j w_j / sum B_i w_i are >= 0 and sum to 1), so the box of the P_j contains it.
//
// Tight box. Per axis x(u) = X(u) / W(u), x' = (X' W - X W') / W^2: x' vanishes where the
// numerator N = X' W - X W' does, a polynomial of degree 2p - 2 (the u^(2p-1) terms cancel;
// p - 1 for a polynomial piece, W constant). Its Bernstein coefficients of degree 2p - 1 come
// exactly from the control points (the product rule of Bernstein polynomials). A sub-interval
// whose coefficients are all of one strict sign holds no root (the Bernstein form is a
// convex combination of them); the others are halved (de Casteljau at 1/2) down to a width of
// kRootWidth, then a sign change of N across the leaf is refined by bisection to a double,
// otherwise its midpoint is taken. The box is that of x at the ends and at those points: each
// is a point of the curve, so the box is never too large; one that misses an extremum by
// |u - u*| <= kRootWidth / 2 falls short by at most R2 kRootWidth^2 / 8 (R2 >= sup |x''|),
// below 1e-19 R2.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// An axis-aligned box [lo, hi] (lo <= hi per axis; an empty box has lo > hi).
struct AxisBox {
  Vec3 lo{0.0};
  Vec3 hi{0.0};

  // The box holding nothing (lo = +inf, hi = -inf): the identity of unite().
  static AxisBox empty();
  bool is_empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void include(const Vec3& p);
  void unite(const AxisBox& other);
  bool contains(const AxisBox& inner) const;
  // The Euclidean distance from q to the box (0 inside): a lower bound on the distance from
  // q to anything the box contains.
  double distance(const Vec3& q) const;
};

// The width below which the tight box's root isolation stops halving (see above).
inline constexpr double kRootWidth = 1e-9;

// The box of the Cartesian control points Q_j.xyz / Q_j.w. Precondition: every w > 0 (the
// pieces of a valid NurbsCurve). Throws Error(BadInput) for no points.
AxisBox hull_box(std::span<const Vec4> points);
// The box of the piece itself over u in [0, 1] (see above). An axis whose hull is flat (the
// coordinate constant on the piece) takes the hull's faces, and so does one whose root search
// passes 2^16 intervals (a derivative made only of rounding noise): the hull always contains
// the piece. Throws Error(BadInput) for no points or more than kMaxNurbsDegree + 1.
AxisBox tight_box(std::span<const Vec4> points);

// Per segment and for the whole curve, both boxes.
struct CurveBounds {
  std::vector<AxisBox> segment_tight;
  std::vector<AxisBox> segment_hull;
  AxisBox tight = AxisBox::empty();  // the union of segment_tight
  AxisBox hull = AxisBox::empty();   // the union of segment_hull
};

// Every piece's boxes and their unions. A closed curve's pieces already include the closing
// one, so the pieces say everything. Throws as tight_box.
CurveBounds curve_bounds(std::span<const BezierPiece> pieces);

}  // namespace vks

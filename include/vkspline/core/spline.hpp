// A validated curve of one uniform cubic basis, split into segments.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "vkspline/core/basis.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// How a list of control points is read as a curve.
struct CurveSpec {
  BasisType basis = BasisType::CatmullRom;
  double tension = kDefaultTension;  // Catmull-Rom only: tangent at p_i is s (p_i+1 - p_i-1)
  bool closed = false;               // closed: indices wrap modulo the point count
};

class Spline {
 public:
  // Throws SplineError when the point count does not suit the basis (the message names
  // the minimum or the required form), or a coordinate or the tension is not finite. Keeps
  // the points; a Natural curve also solves its tangents here (in double, linear in n).
  Spline(std::vector<Vec3> points, CurveSpec spec);

  const CurveSpec& spec() const { return spec_; }
  std::span<const Vec3> points() const { return points_; }
  std::size_t segment_count() const { return segment_count_; }

  // The rows of G for basis_matrix(spec): p(u) = [u^3 u^2 u 1] . B . G, gathered by
  // gather_rule(spec.basis). For Natural: (p_k, p_k+1, D_k, D_k+1).
  Segment geometry(std::size_t segment) const;

  // The segment's exact Bezier control points, derived from each type's geometric
  // definition (tangents, B-spline blending), deliberately not through B: the reference
  // evaluator runs on these, so it shares no arithmetic with the basis-matrix product.
  Segment bezier(std::size_t segment) const;

  // Natural only: the solved tangents D_i = p'(u=0) of segment i (empty otherwise).
  std::span<const Vec3> natural_tangents() const { return tangents_; }

  // The list gather_rule() indexes: the points, or for Natural p0, D0, p1, D1, ...
  std::vector<Vec3> gather_source() const;

 private:
  const Vec3& wrap(std::size_t i) const { return points_[i % points_.size()]; }

  std::vector<Vec3> points_;
  CurveSpec spec_;
  std::size_t segment_count_ = 0;
  std::vector<Vec3> tangents_;
};

// The natural cubic's tangents D_i with uniform knots: open curves have p'' = 0 at both
// ends (2D_0 + D_1 = 3(p_1 - p_0), D_i-1 + 4D_i + D_i+1 = 3(p_i+1 - p_i-1), ...), closed
// curves are periodic (a cyclic system). Solved in double on the CPU.
std::vector<Vec3> natural_tangents(std::span<const Vec3> points, bool closed);

}  // namespace vks

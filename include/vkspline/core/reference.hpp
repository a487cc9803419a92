// The double-precision CPU reference evaluator: de Casteljau on each segment's exact Bezier
// form. It is what the GPU output is checked against, so it shares no code path with the
// basis-matrix product the GPU uses.
#pragma once

#include <cstddef>
#include <vector>

#include "vkspline/core/spline.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// A point of a curve with its first and second derivatives with respect to the segment
// parameter u (for the global parameter t = k + u they are the same: dt = du).
struct CurvePoint {
  Vec3 position{0.0};
  Vec3 d1{0.0};
  Vec3 d2{0.0};
};

// de Casteljau's algorithm on one cubic Bezier segment at u (any real u; [0, 1] is the
// segment). The derivatives come from the intermediate points of the same construction.
CurvePoint de_casteljau(const Segment& bezier, double u);

// Curvature |p' x p''| / |p'|^3 (1/length); 0 where p' vanishes (a cusp has no curvature).
double curvature(const CurvePoint& point);

class ReferenceEvaluator {
 public:
  // Keeps each segment's Bezier points (one allocation of 96 bytes a segment), so the
  // evaluator does not refer to `spline` afterwards. Throws nothing of its own.
  explicit ReferenceEvaluator(const Spline& spline);

  std::size_t segment_count() const { return bezier_.size(); }
  const Segment& bezier(std::size_t segment) const { return bezier_[segment]; }

  // segment in [0, segment_count) (a precondition, not checked), u in [0, 1].
  CurvePoint at(std::size_t segment, double u) const;
  double curvature(std::size_t segment, double u) const;

  // The global parameter t in [0, segment_count]: segment floor(t), u = t - floor(t); t equal
  // to segment_count is the end of the last segment. t outside the range is clamped; NaN
  // throws Error(BadInput).
  CurvePoint at_global(double t) const;

 private:
  std::vector<Segment> bezier_;
};

}  // namespace vks

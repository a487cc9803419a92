#include "vkspline/core/reference.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "vkspline/core/error.hpp"

namespace vks {

CurvePoint de_casteljau(const Segment& b, double u) {
  const double v = 1.0 - u;
  // Level 1: three points, level 2: two, level 3: the curve point.
  const Vec3 a0 = v * b[0] + u * b[1];
  const Vec3 a1 = v * b[1] + u * b[2];
  const Vec3 a2 = v * b[2] + u * b[3];
  const Vec3 q0 = v * a0 + u * a1;
  const Vec3 q1 = v * a1 + u * a2;
  CurvePoint out;
  out.position = v * q0 + u * q1;
  // The hodograph of a cubic is 3 (q1 - q0) at the last level; its own hodograph is
  // 6 (a2 - 2 a1 + a0), from the first level.
  out.d1 = 3.0 * (q1 - q0);
  out.d2 = 6.0 * (a2 - 2.0 * a1 + a0);
  return out;
}

double curvature(const CurvePoint& point) {
  const double speed = glm::length(point.d1);
  if (speed == 0.0) return 0.0;
  return glm::length(glm::cross(point.d1, point.d2)) / (speed * speed * speed);
}

ReferenceEvaluator::ReferenceEvaluator(const Spline& spline) {
  bezier_.reserve(spline.segment_count());
  for (std::size_t k = 0; k < spline.segment_count(); ++k) bezier_.push_back(spline.bezier(k));
}

CurvePoint ReferenceEvaluator::at(std::size_t segment, double u) const {
  return de_casteljau(bezier_[segment], u);
}

double ReferenceEvaluator::curvature(std::size_t segment, double u) const {
  return vks::curvature(at(segment, u));
}

CurvePoint ReferenceEvaluator::at_global(double t) const {
  if (std::isnan(t)) throw_bad_input("the global curve parameter is NaN");
  const double count = static_cast<double>(bezier_.size());
  t = std::clamp(t, 0.0, count);
  const double k = std::min(std::floor(t), count - 1.0);
  return at(static_cast<std::size_t>(k), t - k);
}

}  // namespace vks

#include "vkspline/core/spline.hpp"

#include <cmath>
#include <string>

#include "core/tridiagonal.hpp"
#include "vkspline/core/error.hpp"

namespace vks {

std::vector<Vec3> natural_tangents(std::span<const Vec3> p, bool closed) {
  const std::size_t n = p.size();
  std::vector<double> a(n, 1.0), b(n, 4.0), c(n, 1.0);
  std::vector<Vec3> d(n);
  if (closed) {
    for (std::size_t i = 0; i < n; ++i) d[i] = 3.0 * (p[(i + 1) % n] - p[(i + n - 1) % n]);
    return solve_cyclic_tridiagonal(a, b, c, d);
  }
  b[0] = b[n - 1] = 2.0;
  d[0] = 3.0 * (p[1] - p[0]);
  d[n - 1] = 3.0 * (p[n - 1] - p[n - 2]);
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = 3.0 * (p[i + 1] - p[i - 1]);
  return solve_tridiagonal(a, b, c, d);
}

Spline::Spline(std::vector<Vec3> points, CurveSpec spec) : points_(std::move(points)), spec_(spec) {
  if (auto error = point_count_error(spec_.basis, points_.size(), spec_.closed)) {
    throw SplineError(*error);
  }
  if (!std::isfinite(spec_.tension)) throw SplineError("the tension must be a finite number");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Vec3& q = points_[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      throw SplineError("control point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  segment_count_ = vks::segment_count(spec_.basis, points_.size(), spec_.closed);
  if (spec_.basis == BasisType::Natural) tangents_ = vks::natural_tangents(points_, spec_.closed);
}

Segment Spline::geometry(std::size_t k) const {
  if (spec_.basis == BasisType::Natural) {
    const std::size_t n = points_.size();
    return {points_[k], points_[(k + 1) % n], tangents_[k], tangents_[(k + 1) % n]};
  }
  const GatherRule rule = gather_rule(spec_.basis);
  const std::size_t base = rule.stride * k;
  return {wrap(base + rule.offsets[0]), wrap(base + rule.offsets[1]), wrap(base + rule.offsets[2]),
          wrap(base + rule.offsets[3])};
}

Segment Spline::bezier(std::size_t k) const {
  const std::size_t n = points_.size();
  // A cubic with end points a, b and end tangents ta, tb (per unit u) has Bezier points
  // a, a + ta/3, b - tb/3, b.
  auto from_hermite = [](const Vec3& a, const Vec3& b, const Vec3& ta, const Vec3& tb) {
    return Segment{a, a + ta / 3.0, b - tb / 3.0, b};
  };
  switch (spec_.basis) {
    case BasisType::Bezier:
      return {wrap(3 * k), wrap(3 * k + 1), wrap(3 * k + 2), wrap(3 * k + 3)};
    case BasisType::Hermite:
      return from_hermite(wrap(2 * k), wrap(2 * k + 2), wrap(2 * k + 1), wrap(2 * k + 3));
    case BasisType::Natural:
      return from_hermite(points_[k], points_[(k + 1) % n], tangents_[k], tangents_[(k + 1) % n]);
    case BasisType::CatmullRom: {
      // Runs from p1 to p2 with tangents s (p2 - p0) and s (p3 - p1).
      const double s = spec_.tension;
      const Vec3 &p0 = wrap(k), &p1 = wrap(k + 1), &p2 = wrap(k + 2), &p3 = wrap(k + 3);
      return from_hermite(p1, p2, s * (p2 - p0), s * (p3 - p1));
    }
    case BasisType::BSpline: {
      // Boehm: the B-spline polygon's thirds, then the end points at the blended averages.
      const Vec3 &p0 = wrap(k), &p1 = wrap(k + 1), &p2 = wrap(k + 2), &p3 = wrap(k + 3);
      const Vec3 b1 = (2.0 * p1 + p2) / 3.0;
      const Vec3 b2 = (p1 + 2.0 * p2) / 3.0;
      const Vec3 left = (p0 + 2.0 * p1) / 3.0;   // the previous segment's b2
      const Vec3 right = (2.0 * p2 + p3) / 3.0;  // the next segment's b1
      return {(left + b1) / 2.0, b1, b2, (b2 + right) / 2.0};
    }
  }
  return {};
}

std::vector<Vec3> Spline::gather_source() const {
  if (spec_.basis != BasisType::Natural) return points_;
  std::vector<Vec3> out;
  out.reserve(2 * points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    out.push_back(points_[i]);
    out.push_back(tangents_[i]);
  }
  return out;
}

}  // namespace vks

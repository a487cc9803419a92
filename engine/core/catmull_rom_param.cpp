#include "vkspline/core/catmull_rom_param.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "vkspline/core/basis.hpp"
#include "vkspline/core/error.hpp"

namespace vks {
namespace {

// |v| scaled by its largest component, so that neither squaring a tiny difference (to 0) nor a
// huge one (to Inf) loses it: the result is 0 only for v = 0.
double robust_length(const Vec3& v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (m == 0.0 || !std::isfinite(m)) return m;
  const Vec3 s = v / m;
  return m * std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
}

// v / d, or 0 where d is 0 (coincident points: see the header).
Vec3 ratio(const Vec3& v, double d) {
  return d > 0.0 ? v / d : Vec3(0.0);
}
double ratio(double a, double d) {
  return d > 0.0 ? a / d : 0.0;
}

void check(std::span<const Vec3> points, double alpha, bool closed) {
  if (!(alpha >= 0.0 && alpha <= 1.0)) {
    throw SplineError("alpha must be a number from 0 (uniform) to 1 (chordal), got " +
                      std::to_string(alpha));
  }
  if (auto error = point_count_error(BasisType::CatmullRom, points.size(), closed)) {
    throw SplineError(*error);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& q = points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      throw SplineError("control point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

std::size_t count(std::size_t n, bool closed) {
  return closed ? n : n - 3;
}

}  // namespace

std::array<double, 3> catmull_rom_intervals(const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                            const Vec3& p3, double alpha) {
  // pow(0, 0) = 1: alpha 0 gives unit intervals even for equal points, the uniform curve.
  return {std::pow(robust_length(p1 - p0), alpha), std::pow(robust_length(p2 - p1), alpha),
          std::pow(robust_length(p3 - p2), alpha)};
}

Segment catmull_rom_segment(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                            double alpha) {
  return catmull_rom_segment(p0, p1, p2, p3, catmull_rom_intervals(p0, p1, p2, p3, alpha));
}

Segment catmull_rom_segment(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                            const std::array<double, 3>& intervals) {
  const auto [d0, d1, d2] = intervals;
  // The Barry-Goldman cubic on [t1, t2] is the Hermite cubic from p1 to p2 whose tangents
  // (per unit t) are the pyramid's end derivatives
  //   m1 = (p1 - p0)/d0 - (p2 - p0)/(d0 + d1) + (p2 - p1)/d1
  //   m2 = (p2 - p1)/d1 - (p3 - p1)/(d1 + d2) + (p3 - p2)/d2
  // (differentiate the pyramid at t1 and t2; with d = 1 they are the uniform (p2 - p0)/2 and
  // (p3 - p1)/2).
  // Written over the differences and scaled to u (times d1) they read
  //   d1 m1 = (p1 - p0)/d0 * d1^2/(d0 + d1) + (p2 - p1) * d0/(d0 + d1)
  //   d1 m2 = (p2 - p1) * d2/(d1 + d2) + (p3 - p2)/d2 * d1^2/(d1 + d2)
  // whose coefficients stay bounded as any interval shrinks (d1^2 is formed as d1 * (d1 / ..)
  // so that it cannot overflow or underflow), and the Bezier points of a Hermite cubic are
  // p1, p1 + d1 m1 / 3, p2 - d1 m2 / 3, p2.
  const Vec3 out = ratio(p1 - p0, d0) * d1 * ratio(d1, d0 + d1) + (p2 - p1) * ratio(d0, d0 + d1);
  const Vec3 in = (p2 - p1) * ratio(d2, d1 + d2) + ratio(p3 - p2, d2) * d1 * ratio(d1, d1 + d2);
  return {p1, p1 + out / 3.0, p2 - in / 3.0, p2};
}

std::vector<Segment> catmull_rom_segments(std::span<const Vec3> points, double alpha, bool closed) {
  check(points, alpha, closed);
  const std::size_t n = points.size();
  std::vector<Segment> segments(count(n, closed));
  for (std::size_t k = 0; k < segments.size(); ++k) {
    segments[k] = catmull_rom_segment(points[k % n], points[(k + 1) % n], points[(k + 2) % n],
                                      points[(k + 3) % n], alpha);
  }
  return segments;
}

std::vector<double> catmull_rom_knots(std::span<const Vec3> points, double alpha, bool closed) {
  check(points, alpha, closed);
  const std::size_t n = points.size();
  std::vector<double> knots(count(n, closed) + 1, 0.0);
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const Vec3 chord = points[(k + 2) % n] - points[(k + 1) % n];
    knots[k + 1] = knots[k] + std::pow(robust_length(chord), alpha);
  }
  return knots;
}

}  // namespace vks

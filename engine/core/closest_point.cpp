#include "vkspline/core/closest_point.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <queue>
#include <string>

#include "vkspline/core/curve_bounds.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/rational_subdivision.hpp"

namespace vks {
namespace {

constexpr std::size_t kMaxPoints = static_cast<std::size_t>(kMaxNurbsDegree) + 1;
using Points = std::array<Vec4, kMaxPoints>;

// One u-interval [a, b] of segment `segment` waiting to be looked at; its sub-piece is
// pool[node], or for node < 0 the whole piece.
struct Entry {
  double lower = 0.0;
  double a = 0.0;
  double b = 1.0;
  std::size_t segment = 0;
  std::ptrdiff_t node = -1;
  bool operator>(const Entry& other) const { return lower > other.lower; }
};

struct Best {
  std::size_t segment = 0;
  double u = 0.0;
  double distance = std::numeric_limits<double>::infinity();
  double width = 1.0;  // of the interval it was found in
};

void check_query(std::span<const BezierPiece> pieces, const Vec3& q,
                 const ClosestPointOptions& options) {
  if (pieces.empty()) throw_bad_input("the closest point of a curve needs at least one piece");
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
    throw_bad_input("a query point must be finite");
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw_bad_input("the closest point's tolerance must be finite and > 0, got " +
                    std::to_string(options.tolerance));
  }
}

AxisBox box_of(const Points& q, std::size_t n) {
  AxisBox box = AxisBox::empty();
  for (std::size_t j = 0; j < n; ++j) box.include(Vec3(q[j]) / q[j].w);
  return box;
}

// The second-order lower bound on [0, 1] of a sub-piece (its own parameter v): with
// f(v) = |C(v) - q|^2, f'' = 2 (|C'|^2 + (C - q).C'') <= M2 = 2 (R1^2 + (|C(1/2) - q| + R1 / 2)
// R2), so f(v) >= f(1/2) - |f'(1/2)| / 2 - M2 / 8 on [0, 1]. Unlike the box, it is tight to second
// order near a minimum, so the intervals that survive near the optimum stay few.
double taylor_lower_bound(const Points& q, std::size_t n, const Vec3& x) {
  const std::span<const Vec4> points(q.data(), n);
  const RationalBound rb = rational_bound(points);
  if (!rb.valid) return 0.0;
  const std::vector<Vec3> d = rational_bezier_derivatives(points, 0.5, 1);
  const Vec3 r = d[0] - x;
  const double dist = glm::length(r);
  const double f = dist * dist;
  const double df = 2.0 * glm::dot(r, d[1]);
  const double m2 = 2.0 * (rb.r1 * rb.r1 + (dist + 0.5 * rb.r1) * rb.r2);
  const double low = f - 0.5 * std::abs(df) - m2 / 8.0;
  return low > 0.0 ? std::sqrt(low) : 0.0;
}

void halve(const Points& q, std::size_t n, Points& left, Points& right) {
  Points t = q;
  const std::size_t p = n - 1;
  left[0] = t[0];
  right[p] = t[p];
  for (std::size_t r = 1; r <= p; ++r) {
    for (std::size_t i = 0; i + r <= p; ++i) t[i] = 0.5 * (t[i] + t[i + 1]);
    left[r] = t[0];
    right[p - r] = t[p - r];
  }
}

ClosestPoint search(std::span<const BezierPiece> pieces, std::span<const AxisBox> hulls,
                    const Vec3& q, double tolerance, ClosestPointStats* stats) {
  std::vector<Entry> heap;
  heap.reserve(hulls.size());
  for (std::size_t k = 0; k < hulls.size(); ++k) {
    heap.push_back(Entry{hulls[k].distance(q), 0.0, 1.0, k, -1});
  }
  std::make_heap(heap.begin(), heap.end(), std::greater<>());
  std::vector<Points> pool;
  Best best;
  auto consider = [&](std::size_t segment, double u, const Vec4& h, double width) {
    const double d = glm::length(Vec3(h) / h.w - q);
    if (d < best.distance) best = Best{segment, u, d, width};
  };
  while (!heap.empty() && heap.front().lower < best.distance - tolerance) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const Entry e = heap.back();
    heap.pop_back();
    const std::size_t n = pieces[e.segment].points.size();
    Points points{};
    if (e.node < 0) {
      std::copy(pieces[e.segment].points.begin(), pieces[e.segment].points.end(), points.begin());
      if (stats != nullptr) ++stats->segments_examined;
    } else {
      points = pool[static_cast<std::size_t>(e.node)];
    }
    if (stats != nullptr) ++stats->intervals;
    const double width = e.b - e.a;
    consider(e.segment, e.a, points[0], width);
    consider(e.segment, e.b, points[n - 1], width);
    const double mid = 0.5 * (e.a + e.b);
    if (n == 1 || !(mid > e.a && mid < e.b)) continue;  // no finer interval in double
    Points left{};
    Points right{};
    halve(points, n, left, right);
    consider(e.segment, mid, left[n - 1], width);
    const double halves[2][2] = {{e.a, mid}, {mid, e.b}};
    const Points* parts[2] = {&left, &right};
    for (int side = 0; side < 2; ++side) {
      double lower = box_of(*parts[side], n).distance(q);
      if (lower < best.distance - tolerance && n > 1) {
        lower = std::max(lower, taylor_lower_bound(*parts[side], n, q));
      }
      if (!(lower < best.distance - tolerance)) continue;
      pool.push_back(*parts[side]);
      heap.push_back(Entry{lower, halves[side][0], halves[side][1], e.segment,
                           static_cast<std::ptrdiff_t>(pool.size() - 1)});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }

  // Polish: safeguarded Newton on g(u) = (C - q) . C', clamped to the neighbourhood of the
  // best interval, each step kept only if it brings the point nearer.
  const std::span<const Vec4> piece = pieces[best.segment].points;
  const double lo = std::max(0.0, best.u - best.width);
  const double hi = std::min(1.0, best.u + best.width);
  double u = best.u;
  std::vector<Vec3> d = rational_bezier_derivatives(piece, u, 2);
  double dist = glm::length(d[0] - q);
  for (int it = 0; it < 16 && piece.size() > 1; ++it) {
    const Vec3 r = d[0] - q;
    const double g = glm::dot(r, d[1]);
    const double dg = glm::dot(d[1], d[1]) + glm::dot(r, d[2]);
    if (!(dg > 0.0)) break;
    const double next = std::clamp(u - g / dg, lo, hi);
    if (next == u) break;
    std::vector<Vec3> dn = rational_bezier_derivatives(piece, next, 2);
    const double nd = glm::length(dn[0] - q);
    if (!(nd < dist)) break;
    u = next;
    d = std::move(dn);
    dist = nd;
  }
  return ClosestPoint{best.segment, u, d[0], dist};
}

std::vector<AxisBox> hulls_of(std::span<const BezierPiece> pieces) {
  std::vector<AxisBox> hulls;
  hulls.reserve(pieces.size());
  for (const BezierPiece& piece : pieces) {
    if (piece.points.empty() || piece.points.size() > kMaxPoints) {
      throw_bad_input("a piece has " + std::to_string(piece.points.size()) +
                      " control points; the closest point takes 1.." + std::to_string(kMaxPoints));
    }
    hulls.push_back(hull_box(piece.points));
  }
  return hulls;
}

}  // namespace

ClosestPoint closest_point(std::span<const BezierPiece> pieces, const Vec3& q,
                           const ClosestPointOptions& options, ClosestPointStats* stats) {
  check_query(pieces, q, options);
  const std::vector<AxisBox> hulls = hulls_of(pieces);
  return search(pieces, hulls, q, options.tolerance, stats);
}

std::vector<ClosestPoint> closest_points(std::span<const BezierPiece> pieces,
                                         std::span<const Vec3> queries,
                                         const ClosestPointOptions& options,
                                         ClosestPointStats* stats) {
  std::vector<ClosestPoint> out;
  out.reserve(queries.size());
  if (queries.empty()) return out;
  check_query(pieces, queries[0], options);
  const std::vector<AxisBox> hulls = hulls_of(pieces);
  for (const Vec3& q : queries) {
    check_query(pieces, q, options);
    out.push_back(search(pieces, hulls, q, options.tolerance, stats));
  }
  return out;
}

ClosestPoint closest_point_on_segment(const Vec3& a, const Vec3& b, const Vec3& q) {
  const Vec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  const Vec3 p = a + t * ab;
  return ClosestPoint{0, t, p, glm::length(q - p)};
}

ClosestPoint closest_point_on_circle(const Vec3& c, const Vec3& n, double r, const Vec3& q) {
  const Vec3 v = q - c;
  const double dz = glm::dot(v, n);
  const Vec3 radial = v - dz * n;
  const double rho = glm::length(radial);
  Vec3 e;
  if (rho > 0.0) {
    e = radial / rho;
  } else {
    const Vec3 axis = std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    e = glm::normalize(glm::cross(n, axis));
  }
  const double dr = rho - r;
  return ClosestPoint{0, 0.0, c + r * e, std::sqrt(dz * dz + dr * dr)};
}

}  // namespace vks

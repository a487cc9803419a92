#include "vkspline/core/curve_bounds.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/common.hpp>
#include <limits>
#include <string>

#include "vkspline/core/error.hpp"

namespace vks {
namespace {

constexpr std::size_t kMaxPoints = static_cast<std::size_t>(kMaxNurbsDegree) + 1;
// The numerator's Bernstein degree is 2p - 1 (its top coefficient cancels to 2p - 2).
constexpr std::size_t kMaxCoefficients = 2 * kMaxPoints;

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

struct Poly {
  std::array<double, kMaxCoefficients> c{};
  std::size_t n = 0;  // coefficients: degree n - 1
};

// The value of the Bernstein polynomial at t (de Casteljau).
double bernstein_value(const Poly& f, double t) {
  std::array<double, kMaxCoefficients> d = f.c;
  for (std::size_t r = 1; r < f.n; ++r) {
    for (std::size_t i = 0; i + r < f.n; ++i) d[i] = (1.0 - t) * d[i] + t * d[i + 1];
  }
  return d[0];
}

// The halves of f on [0, 1/2] and [1/2, 1] (de Casteljau at 1/2).
void bernstein_halves(const Poly& f, Poly& left, Poly& right) {
  std::array<double, kMaxCoefficients> d = f.c;
  left.n = right.n = f.n;
  const std::size_t m = f.n - 1;
  left.c[0] = d[0];
  right.c[m] = d[m];
  for (std::size_t r = 1; r <= m; ++r) {
    for (std::size_t i = 0; i + r <= m; ++i) d[i] = 0.5 * (d[i] + d[i + 1]);
    left.c[r] = d[0];
    right.c[m - r] = d[m - r];
  }
}

// N = X' W - X W' for axis `axis`, in the Bernstein basis of degree 2p - 1.
Poly derivative_numerator(std::span<const Vec4> q, int axis) {
  const int p = static_cast<int>(q.size()) - 1;
  Poly out;
  if (p == 0) {
    out.n = 1;
    return out;
  }
  const int m = p - 1;  // X', W': degree p - 1
  out.n = static_cast<std::size_t>(m + p + 1);
  for (int k = 0; k <= m + p; ++k) {
    double sum = 0.0;
    for (int i = std::max(0, k - p); i <= std::min(m, k); ++i) {
      const int j = k - i;
      const auto ui = static_cast<std::size_t>(i);
      const auto uj = static_cast<std::size_t>(j);
      const double dx = p * (q[ui + 1][axis] - q[ui][axis]);
      const double dw = p * (q[ui + 1].w - q[ui].w);
      sum += binomial(m, i) * binomial(p, j) * (dx * q[uj].w - q[uj][axis] * dw);
    }
    out.c[static_cast<std::size_t>(k)] = sum / binomial(m + p, k);
  }
  return out;
}

// Parameters where axis' extremes may lie: the ends of every interval where N keeps one sign
// (x monotone there), and inside each leaf of width <= kRootWidth a refined sign change or
// the midpoint.
// Intervals one axis may visit; past it the axis takes its hull faces (always outside the
// curve). Only a derivative made of rounding noise (a coordinate constant to the last bits,
// whose hull is not quite flat) comes near it: a real one has at most 2p - 2 roots, each
// isolated in about 2 log2(1 / kRootWidth) = 60 visits.
constexpr std::size_t kAxisVisits = std::size_t{1} << 16;

// false when the visits ran out (`budget` counts them down).
bool extreme_candidates(const Poly& full, const Poly& f, double a, double b,
                        std::vector<double>& out, std::size_t& budget) {
  if (budget == 0) return false;
  --budget;
  bool nonneg = true;
  bool nonpos = true;
  for (std::size_t i = 0; i < f.n; ++i) {
    nonneg = nonneg && f.c[i] >= 0.0;
    nonpos = nonpos && f.c[i] <= 0.0;
  }
  if (nonneg || nonpos) {
    out.push_back(a);
    out.push_back(b);
    return true;
  }
  if (b - a <= kRootWidth) {
    out.push_back(a);
    out.push_back(b);
    double lo = a;
    double hi = b;
    double flo = bernstein_value(full, lo);
    const double fhi = bernstein_value(full, hi);
    if ((flo < 0.0) != (fhi < 0.0)) {
      for (int it = 0; it < 60 && hi - lo > 0.0; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        const double fm = bernstein_value(full, mid);
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      out.push_back(lo);
      out.push_back(hi);
    } else {
      out.push_back(0.5 * (a + b));
    }
    return true;
  }
  Poly left;
  Poly right;
  bernstein_halves(f, left, right);
  const double mid = 0.5 * (a + b);
  return extreme_candidates(full, left, a, mid, out, budget) &&
         extreme_candidates(full, right, mid, b, out, budget);
}

void check_points(std::span<const Vec4> points, const char* what) {
  if (points.empty() || points.size() > kMaxPoints) {
    throw_bad_input(std::string(what) + " takes 1.." + std::to_string(kMaxPoints) +
                    " control points, got " + std::to_string(points.size()));
  }
}

}  // namespace

AxisBox AxisBox::empty() {
  const double inf = std::numeric_limits<double>::infinity();
  return AxisBox{Vec3(inf), Vec3(-inf)};
}

void AxisBox::include(const Vec3& p) {
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

void AxisBox::unite(const AxisBox& other) {
  lo = glm::min(lo, other.lo);
  hi = glm::max(hi, other.hi);
}

bool AxisBox::contains(const AxisBox& inner) const {
  return lo.x <= inner.lo.x && lo.y <= inner.lo.y && lo.z <= inner.lo.z && hi.x >= inner.hi.x &&
         hi.y >= inner.hi.y && hi.z >= inner.hi.z;
}

double AxisBox::distance(const Vec3& q) const {
  const Vec3 d = glm::max(glm::max(lo - q, q - hi), Vec3(0.0));
  return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

AxisBox hull_box(std::span<const Vec4> points) {
  if (points.empty()) throw_bad_input("hull_box takes at least one control point");
  AxisBox box = AxisBox::empty();
  for (const Vec4& q : points) box.include(Vec3(q) / q.w);
  return box;
}

AxisBox tight_box(std::span<const Vec4> points) {
  check_points(points, "tight_box");
  const AxisBox hull = hull_box(points);
  std::vector<double> us{0.0, 1.0};
  bool use_hull[3] = {false, false, false};
  for (int axis = 0; axis < 3; ++axis) {
    // A flat hull: the coordinate is constant on the piece (it lies in the hull), and its
    // derivative's coefficients would be rounding noise to bisect for nothing.
    if (hull.lo[axis] == hull.hi[axis]) {
      use_hull[axis] = true;
      continue;
    }
    const Poly n = derivative_numerator(points, axis);
    std::size_t budget = kAxisVisits;
    use_hull[axis] = !extreme_candidates(n, n, 0.0, 1.0, us, budget);
  }
  std::sort(us.begin(), us.end());
  us.erase(std::unique(us.begin(), us.end()), us.end());
  AxisBox box = AxisBox::empty();
  for (const double u : us) box.include(rational_bezier_derivatives(points, u, 0)[0]);
  for (int axis = 0; axis < 3; ++axis) {
    if (use_hull[axis]) {
      box.lo[axis] = hull.lo[axis];
      box.hi[axis] = hull.hi[axis];
    }
  }
  return box;
}

CurveBounds curve_bounds(std::span<const BezierPiece> pieces) {
  CurveBounds out;
  out.segment_tight.reserve(pieces.size());
  out.segment_hull.reserve(pieces.size());
  for (const BezierPiece& piece : pieces) {
    out.segment_tight.push_back(tight_box(piece.points));
    out.segment_hull.push_back(hull_box(piece.points));
    out.tight.unite(out.segment_tight.back());
    out.hull.unite(out.segment_hull.back());
  }
  return out;
}

}  // namespace vks

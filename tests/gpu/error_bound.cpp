#include "error_bound.hpp"

#include <algorithm>
#include <cmath>

#include "spline_layout.h"

namespace vks::gpu_test {
namespace {

constexpr double kUnit = 0x1p-24;
constexpr double gamma(int k) {
  return k * kUnit / (1.0 - k * kUnit);
}
constexpr double kReferenceSlack = 0x1p-40;
constexpr double kUnderflow = 0x1p-120;

// Solves the M-matrix system A' y = s over a window: diagonal `diag`, off-diagonals -1.
// All quantities are non-negative, so Thomas in double is accurate to a few 2^-53.
std::vector<Vec3> solve_m_matrix(const std::vector<double>& diag, const std::vector<Vec3>& s) {
  const std::size_t n = diag.size();
  std::vector<double> cp(n);
  std::vector<Vec3> y(n);
  double m = diag[0];
  cp[0] = -1.0 / m;
  y[0] = s[0] / m;
  for (std::size_t k = 1; k < n; ++k) {
    m = diag[k] + cp[k - 1];  // diag - (-1)(cp) with sub-diagonal -1
    cp[k] = -1.0 / m;
    y[k] = (s[k] + y[k - 1]) / m;
  }
  for (std::size_t k = n - 1; k-- > 0;) y[k] = y[k] - cp[k] * y[k + 1];
  return y;
}

}  // namespace

std::vector<Vec3> natural_tangent_bound(std::span<const Vec3> p, std::span<const Vec3> x,
                                        bool closed) {
  const long n = static_cast<long>(p.size());
  auto wrap = [&](long i) {
    if (closed) return static_cast<std::size_t>(((i % n) + n) % n);
    return static_cast<std::size_t>(std::clamp(i, 0L, n - 1));
  };
  std::vector<Vec3> bound(p.size());
  const double second_order = 6.0 * gamma(6) / (1.0 - 6.0 * gamma(6));
  for (long first = 0; first < n; first += VKS_NATURAL_RUN) {
    const long last = std::min(first + VKS_NATURAL_RUN, n) - 1;
    long lo = first - VKS_NATURAL_HALF_WINDOW;
    long hi = last + VKS_NATURAL_HALF_WINDOW;
    if (!closed) {
      lo = std::max(lo, 0L);
      hi = std::min(hi, n - 1);
    }
    const auto rows = static_cast<std::size_t>(hi - lo + 1);
    std::vector<double> diag(rows, 4.0);
    if (!closed && lo == 0) diag.front() = 2.0;
    if (!closed && hi == n - 1) diag.back() = 2.0;
    std::vector<Vec3> s(rows);
    for (std::size_t k = 0; k < rows; ++k) {
      const long row = lo + static_cast<long>(k);
      const Vec3 rho = gamma(3) * 3.0 * (glm::abs(p[wrap(row + 1)]) + glm::abs(p[wrap(row - 1)]));
      Vec3 ax = diag[k] * glm::abs(x[wrap(row)]);
      if (k > 0) ax += glm::abs(x[wrap(row - 1)]);
      if (k + 1 < rows) ax += glm::abs(x[wrap(row + 1)]);
      s[k] = rho + gamma(6) * ax;
    }
    // Truncated edges: the dropped couplings to the true solution outside the window.
    if (closed || lo > 0) s.front() += glm::abs(x[wrap(lo - 1)]);
    if (closed || hi < n - 1) s.back() += glm::abs(x[wrap(hi + 1)]);
    const std::vector<Vec3> v = solve_m_matrix(diag, s);
    Vec3 v_max(0.0);
    for (const Vec3& e : v) v_max = glm::max(v_max, e);
    for (long row = first; row <= last; ++row) {
      bound[static_cast<std::size_t>(row)] =
          v[static_cast<std::size_t>(row - lo)] + second_order * v_max;
    }
  }
  return bound;
}

ErrorBound::ErrorBound(const Spline& spline)
    : spline_(&spline), basis_(basis_matrix(spline.spec().basis, spline.spec().tension)) {
  if (spline.spec().basis == BasisType::Natural) {
    tangent_bound_ =
        natural_tangent_bound(spline.points(), spline.natural_tangents(), spline.spec().closed);
    for (const Vec3& d : spline.natural_tangents()) {
      max_tangent_ = std::max({max_tangent_, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    }
  }
}

SampleBound ErrorBound::at(std::size_t segment, double t) const {
  const Segment g = spline_->geometry(segment);
  std::array<Vec3, 4> e{Vec3(0.0), Vec3(0.0), Vec3(0.0), Vec3(0.0)};
  if (!tangent_bound_.empty()) {
    const std::size_t n = spline_->points().size();
    const Vec3 reference = Vec3(kReferenceSlack * max_tangent_);
    e[2] = tangent_bound_[segment] + reference;
    e[3] = tangent_bound_[(segment + 1) % n] + reference;
  }
  const double powers[4] = {t * t * t, t * t, t, 1.0};
  SampleBound out;
  Vec3 scale_p(0.0), scale_d(0.0);
  for (int r = 0; r < 4; ++r) {
    double w = 0.0, dw = 0.0, m = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double b = std::abs(basis_[r][i]);  // GLM: [column r][row i]
      w += b * powers[i];
      if (i < 3) dw += (3 - i) * b * powers[i + 1];
      m += b;
    }
    const Vec3 magnitude = glm::abs(g[r]) + e[r];
    scale_p += w * glm::abs(g[r]);
    scale_d += dw * glm::abs(g[r]);
    out.position += gamma(18) * w * magnitude + w * e[r] + kReferenceSlack * m * glm::abs(g[r]);
    out.derivative +=
        gamma(15) * dw * magnitude + dw * e[r] + kReferenceSlack * 3.0 * m * glm::abs(g[r]);
  }
  out.position_scale = std::max({scale_p.x, scale_p.y, scale_p.z});
  out.derivative_scale = std::max({scale_d.x, scale_d.y, scale_d.z});
  out.position += Vec3(kUnderflow);
  out.derivative += Vec3(kUnderflow);
  return out;
}

}  // namespace vks::gpu_test

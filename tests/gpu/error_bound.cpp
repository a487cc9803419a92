#include "error_bound.hpp"

#include <algorithm>
#include <cmath>

namespace vks::gpu_test {
namespace {

constexpr double kUnit = 0x1p-24;
constexpr double gamma(int k) {
  return k * kUnit / (1.0 - k * kUnit);
}
constexpr double kReferenceSlack = 0x1p-40;
constexpr double kWorldSlack = 0x1p-48;
constexpr double kUnderflow = 0x1p-120;
// What the windowed solve may cost against the full one, relative to the largest tangent:
// the requirement "the window answer equals the full solve to float precision", stated here
// and not derived from the shader's window (docs/GPU_ERROR_BOUND.md, section 3: W = 32 rows
// give 2^-62.4; any W >= 21 meets 2^-40, W = 6 misses it by 2^27).
constexpr double kTruncationTolerance = 0x1p-40;

// The natural spline's matrix A (open: rows [2 1], [1 4 1] ..., [1 2]; closed: the cyclic
// [1 4 1]) has |A^-1| = A'^-1, A' the M-matrix with the same diagonal and off-diagonals -1
// (A = S A' S, S = diag(+-1)), so |A^-1| y (y >= 0) is a solve with A'. Open: Thomas in double
// (every quantity non-negative: accurate to a few 2^-53). Closed: the cyclic solve is the
// periodic solution of the infinite system, whose inverse is c rho^|i-j| with rho = 2 - sqrt 3
// and c = 1 / (2 sqrt 3) (check: c (4 - 2 rho) = 1 and rho^2 - 4 rho + 1 = 0); the sum is
// taken to |i-j| <= kKernelReach and the rest bounded by its geometric tail.
constexpr int kKernelReach = 40;

std::vector<Vec3> abs_inverse_times(const std::vector<Vec3>& y, bool closed) {
  const std::size_t n = y.size();
  std::vector<Vec3> out(n, Vec3(0.0));
  if (closed) {
    const double rho = 2.0 - std::sqrt(3.0);
    const double c = 1.0 / (2.0 * std::sqrt(3.0));
    Vec3 y_max(0.0);
    for (const Vec3& v : y) y_max = glm::max(y_max, v);
    const Vec3 tail = 2.0 * c * std::pow(rho, kKernelReach + 1) / (1.0 - rho) * y_max;
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 sum = c * y[i];
      double weight = c;
      for (std::size_t k = 1; k <= kKernelReach; ++k) {
        weight *= rho;
        sum += weight * (y[(i + k) % n] + y[(i + n - k % n) % n]);
      }
      out[i] = sum + tail;
    }
    return out;
  }
  std::vector<double> cp(n);
  double m = 2.0;
  cp[0] = -1.0 / m;
  out[0] = y[0] / m;
  for (std::size_t k = 1; k < n; ++k) {
    m = (k + 1 == n ? 2.0 : 4.0) + cp[k - 1];  // diag - (-1)(cp) with sub-diagonal -1
    cp[k] = -1.0 / m;
    out[k] = (y[k] + out[k - 1]) / m;
  }
  for (std::size_t k = n - 1; k-- > 0;) out[k] = out[k] - cp[k] * out[k + 1];
  return out;
}

// |A| z for z >= 0.
std::vector<Vec3> abs_matrix_times(const std::vector<Vec3>& z, bool closed) {
  const std::size_t n = z.size();
  std::vector<Vec3> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool end = !closed && (i == 0 || i + 1 == n);
    out[i] = (end ? 2.0 : 4.0) * z[i];
    if (closed || i > 0) out[i] += z[(i + n - 1) % n];
    if (closed || i + 1 < n) out[i] += z[(i + 1) % n];
  }
  return out;
}

}  // namespace

std::vector<Vec3> natural_tangent_bound(std::span<const Vec3> p, std::span<const Vec3> x,
                                        bool closed) {
  const long n = static_cast<long>(p.size());
  auto wrap = [&](long i) {
    if (closed) return static_cast<std::size_t>(((i % n) + n) % n);
    return static_cast<std::size_t>(std::clamp(i, 0L, n - 1));
  };
  std::vector<Vec3> abs_x(p.size()), rho(p.size());
  double x_max = 0.0;
  for (long i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    abs_x[k] = glm::abs(x[k]);
    rho[k] = gamma(3) * 3.0 * (glm::abs(p[wrap(i + 1)]) + glm::abs(p[wrap(i - 1)]));
    x_max = std::max({x_max, abs_x[k].x, abs_x[k].y, abs_x[k].z});
  }
  // First order: V = |A^-1| (rho + gamma_6 |A| |x|), which bounds every window's
  // |A_W^-1| (rho + gamma_6 A_W |x|) (section 5 of the header).
  std::vector<Vec3> s = abs_matrix_times(abs_x, closed);
  for (std::size_t k = 0; k < s.size(); ++k) s[k] = rho[k] + gamma(6) * s[k];
  const std::vector<Vec3> v = abs_inverse_times(s, closed);
  // Second order: G V with G = gamma_6 |A^-1| |A|, and ||G|| <= 6 gamma_6 for the rest.
  const std::vector<Vec3> gv = abs_inverse_times(abs_matrix_times(v, closed), closed);
  double v_max = 0.0;
  for (const Vec3& e : v) v_max = std::max({v_max, e.x, e.y, e.z});
  const double g = 6.0 * gamma(6);
  const double rest = g * g / (1.0 - g) * v_max + kTruncationTolerance * x_max;
  std::vector<Vec3> bound(p.size());
  for (std::size_t k = 0; k < bound.size(); ++k) bound[k] = v[k] + gamma(6) * gv[k] + Vec3(rest);
  return bound;
}

ErrorBound::ErrorBound(const Spline& spline, const Vec3& origin)
    : spline_(&spline),
      origin_(origin),
      basis_(basis_matrix(spline.spec().basis, spline.spec().tension)) {
  if (spline.spec().basis == BasisType::Natural) {
    std::vector<Vec3> local(spline.points().begin(), spline.points().end());
    for (Vec3& p : local) p -= origin;
    tangent_bound_ = natural_tangent_bound(local, spline.natural_tangents(), spline.spec().closed);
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
  // Rows 2 and 3 of Hermite's and Natural's geometry are tangents: the origin leaves them.
  const BasisType basis = spline_->spec().basis;
  const bool tangent_rows = basis == BasisType::Hermite || basis == BasisType::Natural;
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
    const Vec3 local = glm::abs(g[r] - (tangent_rows && r >= 2 ? Vec3(0.0) : origin_));
    const Vec3 magnitude = local + e[r];
    const Vec3 reference = kReferenceSlack * m * local + kWorldSlack * m * glm::abs(g[r]);
    scale_p += w * local;
    scale_d += dw * local;
    out.position += gamma(18) * w * magnitude + w * e[r] + reference;
    out.derivative += gamma(15) * dw * magnitude + dw * e[r] + 3.0 * reference;
  }
  out.position_scale = std::max({scale_p.x, scale_p.y, scale_p.z});
  out.derivative_scale = std::max({scale_d.x, scale_d.y, scale_d.z});
  out.position += Vec3(kUnderflow);
  out.derivative += Vec3(kUnderflow);
  return out;
}

}  // namespace vks::gpu_test

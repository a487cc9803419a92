#include "core/tridiagonal.hpp"

#include <cassert>

namespace vks {
namespace {

// Thomas algorithm on a right-hand side of any type with + and scalar *.
template <typename T>
std::vector<T> thomas(std::span<const double> a, std::span<const double> b,
                      std::span<const double> c, std::span<const T> d) {
  const std::size_t n = b.size();
  std::vector<double> cp(n);
  std::vector<T> x(n);
  if (n == 0) return x;
  cp[0] = n > 1 ? c[0] / b[0] : 0.0;
  x[0] = d[0] / b[0];
  for (std::size_t i = 1; i < n; ++i) {
    const double m = b[i] - a[i] * cp[i - 1];
    cp[i] = i + 1 < n ? c[i] / m : 0.0;
    x[i] = (d[i] - a[i] * x[i - 1]) / m;
  }
  for (std::size_t i = n - 1; i-- > 0;) x[i] = x[i] - cp[i] * x[i + 1];
  return x;
}

}  // namespace

std::vector<Vec3> solve_tridiagonal(std::span<const double> a, std::span<const double> b,
                                    std::span<const double> c, std::span<const Vec3> d) {
  assert(a.size() == b.size() && c.size() == b.size() && d.size() == b.size());
  return thomas<Vec3>(a, b, c, d);
}

std::vector<Vec3> solve_cyclic_tridiagonal(std::span<const double> a, std::span<const double> b,
                                           std::span<const double> c, std::span<const Vec3> d) {
  const std::size_t n = b.size();
  assert(n >= 3 && a.size() == n && c.size() == n && d.size() == n);
  // A = T + u v^T with u = (gamma, 0, .., 0, c_{n-1}), v = (1, 0, .., 0, a_0 / gamma).
  const double gamma = -b[0];
  std::vector<double> bb(b.begin(), b.end());
  bb[0] = b[0] - gamma;
  bb[n - 1] = b[n - 1] - c[n - 1] * a[0] / gamma;
  const std::vector<Vec3> y = thomas<Vec3>(a, bb, c, d);
  std::vector<double> u(n, 0.0);
  u[0] = gamma;
  u[n - 1] = c[n - 1];
  const std::vector<double> z = thomas<double>(a, bb, c, u);
  const double vz = z[0] + a[0] / gamma * z[n - 1];
  const Vec3 vy = y[0] + a[0] / gamma * y[n - 1];
  const Vec3 factor = vy / (1.0 + vz);
  std::vector<Vec3> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = y[i] - z[i] * factor;
  return x;
}

}  // namespace vks

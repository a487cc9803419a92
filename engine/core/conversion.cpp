#include "vkspline/core/conversion.hpp"

#include <algorithm>
#include <cmath>
#include <glm/matrix.hpp>

#include "vkspline/core/basis.hpp"

namespace vks {
namespace {

double norm1(const glm::dmat4& m) {
  double best = 0.0;
  for (int c = 0; c < 4; ++c) {
    best = std::max(best,
                    std::abs(m[c][0]) + std::abs(m[c][1]) + std::abs(m[c][2]) + std::abs(m[c][3]));
  }
  return best;
}

// Singular in double precision: the condition number says how much of a result an inverse
// would lose (the determinant does not: Catmull-Rom's is s^2 while its condition grows only
// like 36/s).
bool invertible(const glm::dmat4& m) {
  if (glm::determinant(m) == 0.0) return false;
  const double condition = norm1(m) * norm1(glm::inverse(m));
  return std::isfinite(condition) && condition < 1e15;
}

}  // namespace

Segment apply_rows(const glm::dmat4& m, const Segment& g) {
  Segment out{};
  for (int i = 0; i < 4; ++i) {
    Vec3 row(0.0);
    for (int j = 0; j < 4; ++j) row += m[j][i] * g[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = row;
  }
  return out;
}

Segment to_power(const glm::dmat4& basis, const Segment& geometry) {
  return apply_rows(basis, geometry);
}

Segment to_bezier(const glm::dmat4& basis, const Segment& geometry) {
  const glm::dmat4 bezier_inverse = glm::inverse(basis_matrix(BasisType::Bezier));
  return apply_rows(bezier_inverse * basis, geometry);
}

std::optional<Segment> from_bezier(const glm::dmat4& basis, const Segment& bezier) {
  if (!invertible(basis)) return std::nullopt;
  return apply_rows(glm::inverse(basis) * basis_matrix(BasisType::Bezier), bezier);
}

std::optional<Segment> from_power(const glm::dmat4& basis, const Segment& power) {
  if (!invertible(basis)) return std::nullopt;
  return apply_rows(glm::inverse(basis), power);
}

CurvePoint evaluate_matrix_form(const glm::dmat4& basis, const Segment& geometry, double u) {
  const Segment c = to_power(basis, geometry);
  CurvePoint out;
  out.position = ((c[0] * u + c[1]) * u + c[2]) * u + c[3];
  out.d1 = (3.0 * c[0] * u + 2.0 * c[1]) * u + c[2];
  out.d2 = 6.0 * c[0] * u + 2.0 * c[1];
  return out;
}

}  // namespace vks

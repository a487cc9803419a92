// How every GPU pass describes a curve to its shader: B and C = Mbez^-1 B row by row
// in float (rounded once from the double matrices engine/core defines), the gather rule, and
// the length of the gather source. One definition, so the evaluator, the subdivider, the
// tessellator and the coaster's mesh pass see bit-identical constants.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include "vkspline/core/basis.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu {

struct CurveConstants {
  glm::vec4 basis_rows[4];   // basis_rows[i][r] = B(i, r): multiplies u^(3-i) in G row r's weight
  glm::vec4 bezier_rows[4];  // bezier_rows[j][r] = C(j, r): Bezier point j = sum_r C(j, r) G_r
  glm::uvec4 gather_offsets;
  std::uint32_t gather_stride;
  std::uint32_t source_count;  // n, or 2n for Natural's interleaved p, D list
};

inline CurveConstants curve_constants(const CurveSpec& spec, std::size_t point_count) {
  CurveConstants out{};
  // GLM is column-major: m[column][row].
  const glm::dmat4 b = basis_matrix(spec.basis, spec.tension);
  const glm::dmat4 c = glm::inverse(basis_matrix(BasisType::Bezier)) * b;
  for (int i = 0; i < 4; ++i) {
    for (int r = 0; r < 4; ++r) {
      out.basis_rows[i][r] = static_cast<float>(b[r][i]);
      out.bezier_rows[i][r] = static_cast<float>(c[r][i]);
    }
  }
  const GatherRule rule = gather_rule(spec.basis);
  out.gather_offsets =
      glm::uvec4(rule.offsets[0], rule.offsets[1], rule.offsets[2], rule.offsets[3]);
  out.gather_stride = rule.stride;
  const bool natural = spec.basis == BasisType::Natural;
  out.source_count = static_cast<std::uint32_t>(natural ? 2 * point_count : point_count);
  return out;
}

// The constants of any source: a uniform cubic's as above; pieces gather degree + 1 points a
// piece (no basis: the shaders evaluate the Bezier form directly).
inline CurveConstants source_constants(const CurveSource& source) {
  if (!source.is_pieces()) return curve_constants(source.spec(), source.curve().point_count());
  CurveConstants out{};
  const auto points = static_cast<std::uint32_t>(source.pieces().degree() + 1);
  out.gather_stride = points;
  out.source_count = static_cast<std::uint32_t>(source.segment_count() * points);
  return out;
}

// Copies the constants into a shader-layout struct (push constants or a parameter block)
// that has basis_rows, gather_offsets, gather_stride, source_count, and maybe bezier_rows.
template <typename Layout>
void write_curve_constants(Layout& out, const CurveConstants& c) {
  for (int i = 0; i < 4; ++i) out.basis_rows[i] = c.basis_rows[i];
  if constexpr (requires { out.bezier_rows[0]; }) {
    for (int i = 0; i < 4; ++i) out.bezier_rows[i] = c.bezier_rows[i];
  }
  out.gather_offsets = c.gather_offsets;
  out.gather_stride = c.gather_stride;
  out.source_count = c.source_count;
}

}  // namespace vks::gpu

// The derived float32 error bound of the GPU evaluation, computed in double from the data.
//
// Notation: u = 2^-24 (float unit roundoff), gamma_k = k u / (1 - k u), theta_k any number with
// |theta_k| <= gamma_k (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., 3.1).
// B is the basis matrix (row i multiplies t^(3-i), t the segment parameter), G_r the rows of the
// gathered geometry, per coordinate.
//
// 1. Inputs. Control points are rounded to float once: G_r (1 + theta_1). B is built in double
//    by engine/core and rounded once to float (exact for the integer matrices; Catmull-Rom's
//    s K1 + K0 and the B-spline's /6 are rounded): B_ir (1 + theta_1). The parameter is
//    t~ = fl(j * fl(1/N)) = t (1 + theta_2) (t = 0 and t = 1 are exact).
// 2. Weights (evaluate.comp): w_r = ((B_0r t + B_1r) t + B_2r) t + B_3r by Horner. Higham (5.3):
//    Horner of degree d returns sum_i a_i x^i (1 + theta_2i) (theta_i with an FMA); with
//    x^i = t^i (1 + theta_2i) and the coefficient's theta_1 the t^3 term carries theta_13, so
//       w^_r = sum_i B_ir t^(3-i) (1 + theta_13).
//    Derivative weights dw_r = ((3t) B_0r + 2 B_1r) t + B_2r: the t^2 term carries theta_1 (B)
//    + theta_3 (3 t~) + theta_4 (t~) + 2 products and 2 sums = theta_10.
// 3. Dot products p = sum_r w_r G_r: each term gets at most one product and three sums, in any
//    association, fused or not: theta_4. With the input rounding of G that is, per term,
//       position:   (1 + theta_13)(1 + theta_4)(1 + theta_1) = 1 + theta_18,
//       derivative: 1 + theta_15,
//    hence, per coordinate,
//       |p^ - p|   <= gamma_18 sum_r W_r |G_r|,   W_r  = sum_{i=0..3} |B_ir| t^(3-i)
//       |dp^ - dp| <= gamma_15 sum_r W'_r |G_r|,  W'_r = sum_{i=0..2} (3-i) |B_ir| t^(2-i)
//    These hold with or without FMA contraction: the counts follow the longest chain of
//    roundings, which fusing only shortens.
// 4. Natural. G rows 2, 3 are the GPU's tangents D^ = D + E with |E| <= e (below). Then
//       |p^ - p| <= gamma_18 sum_r W_r (|G_r| + e_r) + sum_r W_r e_r      (e_0 = e_1 = 0)
//    and likewise for the derivative.
// 5. The tangent solve (natural_tangents.comp). Each run's window [lo, hi] solves A_W x = r~:
//    - rhs r~_i = fl(3 fl(p^_i+1 - p^_i-1)): |r~ - r| <= gamma_3 * 3 (|p_i+1| + |p_i-1|) = rho_i.
//    - Thomas with host-rounded reciprocal pivots, no division: the factors L U equal A_W up
//      to gamma_1 |A_W| (|L||U| = A_W: every entry is positive), the forward pass perturbs L by
//      gamma_2, the back pass U by gamma_1 (fused or not), so (A_W + dA) x^ = r~ with
//      |dA| <= gamma_6 A_W (one spare gamma for the double pivots). Higham Thm 9.14 in form.
//    - truncation: x_W - x = A_W^-1 (x_lo-1 e_lo + x_hi+1 e_hi) for the edges that are not the
//      true ends of an open curve.
//    So |x^ - x| <= |A_W^-1| (rho + gamma_6 A_W |x|) + G_W |x^ - x| + truncation, G_W =
//    gamma_6 |A_W^-1| A_W, ||G_W|| <= 6 gamma_6 (||A_W^-1|| <= 1, ||A_W|| <= 6). The bound
//    does not depend on where the shader puts its windows: |A_W^-1| is the inverse of the
//    M-matrix A'_W (negated off-diagonals, A_W = S A'_W S), a principal submatrix of A' (open)
//    or of the infinite [-1 4 -1] (closed, unrolled), and an M-matrix's principal submatrix
//    has an inverse no larger than the matching block of the whole inverse. Hence, with the
//    whole system's |A^-1| = A'^-1 (open: the full tridiagonal; closed: the cyclic one),
//       V = |A^-1| (rho + gamma_6 |A| |x|),
//       |x^ - x| <= V + gamma_6 |A^-1| |A| V + (6 gamma_6)^2 / (1 - 6 gamma_6) max V + T,
//    T the truncation the test allows: 2^-40 max |x| (error_bound.cpp's
//    kTruncationTolerance), a requirement fixed in the test, not the shader's own window.
// 6. The double reference (de Casteljau on the exact Bezier form, Sherman-Morrison tangents)
//    has its own error of order 2^-53; 2^-40 sum_r M_r |G_r - o_r| (M_r = sum_i |B_ir|) and
//    2^-40 max|D| cover it, 2^-48 sum_r M_r |G_r| its rounding of world coordinates (and the
//    double addition of the origin to the GPU's result), and 2^-120 the flushed float
//    denormals.
// 7. The local origin (core/local_origin.hpp). The GPU holds positions as G_r - o (computed
//    in double: exact, or off by 2^-53 of the extent) and returns p - o; everything above
//    holds with G_r replaced by G_r - o_r, where o_r = o for the rows that are positions and
//    0 for the tangent rows (Hermite's and Natural's rows 2 and 3), and the Natural tangents'
//    rhs from the local points. So the bound scales with the curve's extent, not with its
//    distance from the world origin.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "vkspline/core/spline.hpp"
#include "vkspline/core/vec.hpp"

namespace vks::gpu_test {

struct SampleBound {
  Vec3 position{0.0};
  Vec3 derivative{0.0};
  // max over coordinates of sum_r W_r |G_r| (and W'_r): the magnitude the rounding acts on.
  double position_scale = 0.0;
  double derivative_scale = 0.0;
};

// e of section 5: per point and coordinate, the bound on the GPU tangent's error.
std::vector<Vec3> natural_tangent_bound(std::span<const Vec3> points,
                                        std::span<const Vec3> tangents, bool closed);

class ErrorBound {
 public:
  // `origin`: the one the GPU evaluated relative to (gpu::ResidentCurve::origin()).
  explicit ErrorBound(const Spline& spline, const Vec3& origin = Vec3(0.0));
  SampleBound at(std::size_t segment, double t) const;

 private:
  const Spline* spline_;
  Vec3 origin_;
  glm::dmat4 basis_;
  std::vector<Vec3> tangent_bound_;  // Natural only
  double max_tangent_ = 0.0;
};

}  // namespace vks::gpu_test

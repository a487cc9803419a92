// The basis matrices of every uniform cubic, as plain literals that both C++ and GLSL include.
//
// p(u) = [u^3 u^2 u 1] . B . G, where G holds a segment's four control vectors as rows.
// Each macro lists B row by row (row i multiplies u^(3-i)). GLSL builds a matrix with
// transpose(mat4(ROWS)) and C++ with the same transpose of a column-major literal, so one
// list of numbers serves both sides.
//
// Catmull-Rom is linear in its tension s: B(s) = s * K1 + K0.
#ifndef VKSPLINE_BASIS_MATRICES_H
#define VKSPLINE_BASIS_MATRICES_H

// The rows stay one to a line, aligned.
// clang-format off

// Hermite, G = (p0, p1, t0, t1).
#define VKS_HERMITE_ROWS \
   2.0, -2.0,  1.0,  1.0, \
  -3.0,  3.0, -2.0, -1.0, \
   0.0,  0.0,  1.0,  0.0, \
   1.0,  0.0,  0.0,  0.0

// Bezier, G = (b0, b1, b2, b3).
#define VKS_BEZIER_ROWS \
  -1.0,  3.0, -3.0,  1.0, \
   3.0, -6.0,  3.0,  0.0, \
  -3.0,  3.0,  0.0,  0.0, \
   1.0,  0.0,  0.0,  0.0

// Catmull-Rom with tension s, G = (p0, p1, p2, p3); the curve runs from p1 to p2.
// B(s) = s * K1 + K0; at s = 1/2 the familiar rows (-1 3 -3 1)/2, (2 -5 4 -1)/2, (-1 0 1 0)/2,
// (0 2 0 0)/2.
#define VKS_CATMULL_ROM_K1_ROWS \
  -1.0, -1.0,  1.0,  1.0, \
   2.0,  1.0, -2.0, -1.0, \
  -1.0,  0.0,  1.0,  0.0, \
   0.0,  0.0,  0.0,  0.0
#define VKS_CATMULL_ROM_K0_ROWS \
   0.0,  2.0, -2.0,  0.0, \
   0.0, -3.0,  3.0,  0.0, \
   0.0,  0.0,  0.0,  0.0, \
   0.0,  1.0,  0.0,  0.0

// Uniform cubic B-spline, G = (p0, p1, p2, p3); every entry is to be divided by 6.
#define VKS_BSPLINE_ROWS_TIMES_6 \
  -1.0,  3.0, -3.0,  1.0, \
   3.0, -6.0,  3.0,  0.0, \
  -3.0,  0.0,  3.0,  0.0, \
   1.0,  4.0,  1.0,  0.0

// clang-format on

#endif

// Frames along a curve given as pieces (rational Bezier, any degree): the Frenet frame, with
// its zero-curvature case, and the rotation-minimizing frame (RMF), with curvature and
// torsion at every sample. Double precision, no Vulkan: the reference gpu::Framer is tested
// against, and what `vkspline frames` prints when it runs on the CPU. docs/FRAMES.md has the
// definitions, the zero-curvature rule and the GPU's error bound.
//
// The frames are evaluated at given samples (piece, u, s), for example an even spacing by arc
// length; they need not be even. Every derivative is taken by the piece's own u and turned
// into the arc-length quantities by the usual formulas, so the results do not depend on how
// the curve is parameterized:
//   kappa = |C' x C''| / |C'|^3,   tau = (C' x C'') . C''' / |C' x C''|^2   (the curve's units).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// Where a frame is wanted: piece `segment` (0-based) at its own parameter u in [0, 1], at arc
// length s from the start (the holonomy is spread by s / length; s is reported as given).
struct FrameParameter {
  std::uint32_t segment = 0;
  double u = 0.0;
  double s = 0.0;
};

enum class CurveFrameMethod {
  // Wang, Juttler, Zheng, Liu, "Computation of rotation minimizing frames", ACM TOG 27(1),
  // 2008: the normal carried from sample to sample by two reflections (no twist of its own).
  RotationMinimizing,
  // The Frenet frame: normal = the part of C'' perpendicular to C', binormal = T x N. Where the
  // curvature is (nearly) zero it is undefined; there the frame is the rotation-minimizing
  // continuation of the last defined Frenet frame (before the first defined one: of the
  // rotation-minimizing frame's first frame). See frenet_defined().
  Frenet,
};

struct CurveFrameOptions {
  CurveFrameMethod method = CurveFrameMethod::RotationMinimizing;
  // The first normal (RMF, and Frenet before its first defined sample): `up` made
  // perpendicular to the first tangent. Where they are parallel (the perpendicular part under
  // 1e-6 of |up|: a vertical start), the world axis least parallel to the tangent is used
  // instead, as ride.hpp's FrameOptions::up does.
  Vec3 up{0.0, 0.0, 1.0};
  // Closed curves, RMF only: spread the holonomy (the twist the RMF has picked up when it
  // comes back to the start) evenly over the arc length, rotating each normal about its own
  // tangent by -holonomy * s / length, so that the frame at s = length meets the one at 0.
  bool distribute_holonomy = true;
  // The zero-curvature threshold of frenet_defined() (relative, dimensionless).
  double zero_curvature = 1e-4;
};

// One sample: tangent, normal and binormal orthonormal and right-handed (B = T x N).
struct FrameSample {
  double s = 0.0;
  Vec3 position{0.0};
  Vec3 tangent{1.0, 0.0, 0.0};
  Vec3 normal{0.0, 0.0, 1.0};
  Vec3 binormal{0.0, -1.0, 0.0};
  double curvature = 0.0;  // 1 / (the curve's units)
  double torsion = 0.0;    // 1 / (the curve's units); 0 where `frenet` is false
  bool frenet = false;     // the Frenet frame is defined here (frenet_defined)
};

struct CurveFrames {
  std::vector<FrameSample> samples;
  // Closed curves with distribute_holonomy and the RMF: the twist (radians, about the first
  // tangent, right-handed) the undistributed frame had on coming back to the start; else 0.
  double holonomy = 0.0;
  // The first normal fell back to a world axis (the first tangent parallel to `up`).
  bool used_fallback_up = false;
};

// C, C', C'', C''' of a rational Bezier piece at u, derivatives by u: de Casteljau in four
// dimensions, then the generalized quotient rule (rational_bezier_derivatives).
struct PieceDerivatives {
  Vec3 d[4];
};
PieceDerivatives piece_derivatives(const BezierPiece& piece, double u);

// kappa and tau from C', C'', C''' by any parameter (0 and 0 where C' x C'' vanishes; tau 0
// where C' vanishes).
struct CurvatureTorsion {
  double curvature = 0.0;
  double torsion = 0.0;
};
CurvatureTorsion curvature_torsion(const Vec3& d1, const Vec3& d2, const Vec3& d3);

// Whether the Frenet frame is defined at a point with derivatives d1 = C', d2 = C'' (any
// parameter) on a curve of total length `length`: |C' x C''| > eps |C'| max(|C''|, |C'|^2 /
// length). That is: the angle between C' and C'' is above eps radians (so that the rounding of
// C' x C'', about 1e-7 |C'| |C''| in float32, cannot decide the normal), and the curvature is
// above eps / length (a radius of curvature under 1 / eps curve lengths: straighter is a
// straight line). eps = CurveFrameOptions::zero_curvature; the GPU applies the same test.
bool frenet_defined(const Vec3& d1, const Vec3& d2, double length, double eps);

// The frames at `samples` (in order along the curve) of the curve made of `pieces` (closed:
// the last piece ends where the first begins), of total arc length `length` (> 0).
// RMF: sequential double reflection from sample to sample (one Gram-Schmidt step a sample
// keeps the normal orthonormal to rounding); on closed curves the last sample is carried one
// more step, to the start (piece 0, u = 0), to measure the holonomy. Tangent: C' / |C'|, or
// where C' vanishes (a cusp) C'' / |C''|. Throws Error(BadInput) for no pieces or samples, a
// segment out of range, a u outside [0, 1] or not finite, a non-finite s, a length that is
// not positive and finite, a zero or non-finite up, or a zero_curvature that is negative or
// not finite. Costs a few piece evaluations and one FrameSample (128 bytes) a sample.
CurveFrames curve_frames(std::span<const BezierPiece> pieces, bool closed,
                         std::span<const FrameParameter> samples, double length,
                         const CurveFrameOptions& options = {});

// One double-reflection step of the RMF (Wang et al. 2008): the normal r at the point x0 with
// unit tangent t0 carried to x1 with unit tangent t1, exactly as curve_frames carries it
// (coincident points: the least rotation between the tangents; a reflected tangent that
// already is t1: r made perpendicular to t1). Returns a unit vector perpendicular to t1.
Vec3 double_reflection(const Vec3& x0, const Vec3& t0, const Vec3& x1, const Vec3& t1,
                       const Vec3& r);

// The first normal: `up` made perpendicular to the unit tangent t0, or the world axis least
// parallel to t0 where that part is under 1e-6 |up| (fallback set true).
Vec3 first_normal(const Vec3& t0, const Vec3& up, bool* fallback = nullptr);

}  // namespace vks

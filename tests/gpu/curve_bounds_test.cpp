// gpu::BoundsPass against the CPU reference (vks::tight_box, vks::hull_box on the double
// pieces of PiecesBound), NURBS of degree 1..7 with weights (open and periodic), parameterized
// Catmull-Rom and uniform cubics through ResidentPieces::bezier, and every bundled track.
// The derived bound (docs/CLOSEST_POINT.md), per face, with P = the evaluation bound of
// PiecesBound at the face's float u (the coordinate's), P_sup its largest over 257 u and the
// face's u, and S = eps_N / W_min^2 + R2 2^-2L / 8 the most a root the float coefficients hid
// (eps_N: their rounding (41p + 8) u Abs plus the pieces' own error carried into N) or the
// leaf's midpoint missed:
//   face_cpu - P_sup - S <= face_gpu (outward)   and   face_gpu <= face_cpu + P (inward)
// for the upper faces, mirrored for the lower. Hull faces: within the pieces' error carried
// through the division, (e + |x| e_w) / (w - e_w) + 3u |x|. The worst is printed.
#include "vkspline/gpu/curve_bounds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "gpu_fixture.hpp"
#include "nurbs_cases.hpp"
#include "nurbs_circle.hpp"
#include "pieces_bound.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/curve_bounds.hpp"
#include "vkspline/core/rational_subdivision.hpp"
#include "vkspline/core/track.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;
constexpr double kU = 0x1p-24;

struct BoundsCase {
  std::string label;
  std::unique_ptr<gpu::ResidentCurve> points;
  std::unique_ptr<gpu::ResidentPieces> pieces;
  std::unique_ptr<gpu::CurveSource> source;
  PiecesBound bound;
};

// The largest rounding of N's float coefficients, and of the pieces' own error carried into
// N, for axis `axis` of piece k (see the header comment).
double coefficient_error(const PiecesBound& bound, std::size_t k, int axis) {
  const std::vector<Vec4>& q = bound.piece(k);
  const Vec4& e = bound.piece_error(k);
  const int p = static_cast<int>(q.size()) - 1;
  double abs_terms = 0.0;
  double w_max = 0.0;
  double x_max = 0.0;
  double dx_max = 0.0;
  double dw_max = 0.0;
  for (int j = 0; j <= p; ++j) {
    w_max = std::max(w_max, q[j].w);
    x_max = std::max(x_max, std::abs(q[j][axis]));
    abs_terms = std::max(abs_terms, 0.0);
  }
  for (int i = 0; i < p; ++i) {
    dx_max = std::max(dx_max, p * std::abs(q[i + 1][axis] - q[i][axis]));
    dw_max = std::max(dw_max, p * std::abs(q[i + 1].w - q[i].w));
  }
  // Sum over i of the product-rule weights is 1 (Vandermonde): |terms| <= dx W + X dw.
  abs_terms = dx_max * w_max + x_max * dw_max;
  const double rounding = (41.0 * p + 8.0) * kU * abs_terms;
  const double carried =
      2.0 * p * e[axis] * w_max + dx_max * e.w + e[axis] * dw_max + 2.0 * p * x_max * e.w;
  return rounding + carried;
}

struct Report {
  double outward = 0.0;  // the GPU's face beyond the CPU's, of P
  double inward = 0.0;   // short of it, of P_sup + S
  double hull = 0.0;
  std::size_t faces = 0;
  std::size_t hull_faces = 0;  // tight faces that fell back to the hull (u = -1)
  std::size_t violations = 0;
  std::string first;
};

void check(gpu::BoundsPass& pass, const BoundsCase& c, Report& r) {
  const std::vector<gpu::GpuSegmentBounds> rows = pass.segment_bounds(*c.source);
  ASSERT_EQ(rows.size(), c.bound.piece_count()) << c.label;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::vector<Vec4>& q = c.bound.piece(k);
    const AxisBox tight = tight_box(q);
    const AxisBox hull = hull_box(q);
    const RationalBound rb = rational_bound(q);
    double w_min = 1e300;
    for (const Vec4& v : q) w_min = std::min(w_min, v.w);
    w_min -= c.bound.piece_error(k).w;
    double p_sup[3] = {0, 0, 0};
    for (int j = 0; j <= 256; ++j) {
      const Vec3 b = c.bound.at_parameter(k, static_cast<float>(j / 256.0)).position_bound;
      for (int a = 0; a < 3; ++a) p_sup[a] = std::max(p_sup[a], b[a]);
    }
    const gpu::GpuSegmentBounds& g = rows[k];
    for (int a = 0; a < 3; ++a) {
      const double s = coefficient_error(c.bound, k, a) / (w_min * w_min) +
                       rb.r2 * std::ldexp(1.0, -2 * VKS_BOUNDS_MAX_LEVEL) / 8.0;
      // u = -1: the axis's search ran out of steps and took the hull's face (checked below).
      const bool hull_hi_face = g.tight_hi_u[a] < 0.0f;
      const bool hull_lo_face = g.tight_lo_u[a] < 0.0f;
      const double p_hi =
          hull_hi_face ? 0.0 : c.bound.at_parameter(k, g.tight_hi_u[a]).position_bound[a];
      const double p_lo =
          hull_lo_face ? 0.0 : c.bound.at_parameter(k, g.tight_lo_u[a]).position_bound[a];
      const double sup_hi = std::max(p_sup[a], p_hi);
      const double sup_lo = std::max(p_sup[a], p_lo);
      const double tiny = 1e-15 * (1.0 + std::abs(tight.hi[a]) + std::abs(tight.lo[a]));
      const double out_hi = g.tight_hi[a] - tight.hi[a];  // > 0: the GPU's face outside
      const double out_lo = tight.lo[a] - g.tight_lo[a];
      // Hull faces: the GPU's hull face itself, so outside the piece to its own error.
      const Vec4& e = c.bound.piece_error(k);
      const double x = std::max(std::abs(hull.lo[a]), std::abs(hull.hi[a]));
      // No bound where the pieces' weight error reaches the weight itself (then none exists).
      const double hb = w_min > 0.0 ? (e[a] + x * e.w) / w_min + 3.0 * kU * x + tiny : 1e300;
      const bool ok_hi = hull_hi_face ? g.tight_hi[a] == g.hull_hi[a] && -out_hi <= hb
                                      : out_hi <= p_hi + tiny && -out_hi <= sup_hi + s + tiny;
      const bool ok_lo = hull_lo_face ? g.tight_lo[a] == g.hull_lo[a] && -out_lo <= hb
                                      : out_lo <= p_lo + tiny && -out_lo <= sup_lo + s + tiny;
      const bool ok = ok_hi && ok_lo;
      r.hull_faces += (hull_hi_face ? 1 : 0) + (hull_lo_face ? 1 : 0);
      r.faces += 2;
      if (!hull_hi_face) {
        r.outward = std::max(r.outward, out_hi / (p_hi + tiny));
        r.inward = std::max(r.inward, -out_hi / (sup_hi + s + tiny));
      }
      if (!hull_lo_face) {
        r.outward = std::max(r.outward, out_lo / (p_lo + tiny));
        r.inward = std::max(r.inward, -out_lo / (sup_lo + s + tiny));
      }
      // Hull: the division of pieces within their error.
      const double hd =
          std::max(std::abs(g.hull_lo[a] - hull.lo[a]), std::abs(g.hull_hi[a] - hull.hi[a]));
      r.hull = std::max(r.hull, hd / hb);
      if (!ok || hd > hb) {
        if (r.violations == 0) {
          char text[400];
          std::snprintf(text, sizeof text,
                        "%s piece %zu axis %d: gpu [%.9g, %.9g] (u %g, %g), cpu [%.9g, %.9g], P "
                        "%g %g, S %g; hull off %g of %g",
                        c.label.c_str(), k, a, g.tight_lo[a], g.tight_hi[a], g.tight_lo_u[a],
                        g.tight_hi_u[a], tight.lo[a], tight.hi[a], p_lo, p_hi, s, hd, hb);
          r.first = text;
        }
        ++r.violations;
      }
    }
  }
}

class CurveBoundsTest : public GpuTest {};

TEST_F(CurveBoundsTest, every_curve_kind_within_the_derived_bound) {
  gpu::BoundsPass pass(context());
  Report r;
  std::uint64_t seed = 4200;
  for (int degree = 1; degree <= kMaxNurbsDegree; ++degree) {
    for (Knots kind : {Knots::Clamped, Knots::NonUniform, Knots::Periodic}) {
      for (Weights weights : {Weights::One, Weights::Extreme}) {
        const NurbsCase nc =
            make_case(degree, kind, weights, 9 + static_cast<std::size_t>(degree), seed++);
        BoundsCase c;
        c.label = nc.label;
        c.pieces = std::make_unique<gpu::ResidentPieces>(
            gpu::ResidentPieces::nurbs(context(), nc.curve, nc.closed, Vec3(0.0)));
        c.source = std::make_unique<gpu::CurveSource>(*c.pieces);
        c.bound = PiecesBound::nurbs(nc.curve);
        check(pass, c, r);
      }
    }
  }
  std::mt19937_64 rng(seed);
  std::vector<Vec3> points;
  for (int i = 0; i < 14; ++i) {
    points.emplace_back(random_float(rng, -10, 10), random_float(rng, -10, 10),
                        random_float(rng, -10, 10));
  }
  for (bool closed : {false, true}) {
    BoundsCase c;
    c.label = closed ? "centripetal closed" : "centripetal open";
    c.points = std::make_unique<gpu::ResidentCurve>(
        context(), points, gpu::ResidentOptions{PointRoles::Positions, Vec3(0.0)});
    c.pieces = std::make_unique<gpu::ResidentPieces>(
        gpu::ResidentPieces::catmull_rom(*c.points, 0.5, closed));
    c.source = std::make_unique<gpu::CurveSource>(*c.pieces);
    c.bound = PiecesBound::catmull_rom(points, 0.5, closed);
    check(pass, c, r);
    for (BasisType basis : {BasisType::BSpline, BasisType::CatmullRom, BasisType::Hermite}) {
      const CurveSpec spec{basis, 0.5, closed};
      BoundsCase u;
      u.label = std::string(basis_name(basis)) + (closed ? " closed" : " open");
      u.points = std::make_unique<gpu::ResidentCurve>(
          context(), points, gpu::ResidentOptions{point_roles(basis), Vec3(0.0)});
      u.source = std::make_unique<gpu::CurveSource>(*u.points, spec);
      u.bound = PiecesBound::bezier(Spline(points, spec));
      check(pass, u, r);
    }
  }
  EXPECT_EQ(r.violations, 0u) << r.first;
  std::printf(
      "[ measured ] bounds, %zu tight faces: outward %.3f of P, inward %.3f of P_sup + S; hull "
      "%.3f of its bound\n",
      r.faces, r.outward, r.inward, r.hull);
}

// A rational curve in the plane x = 5, weights 0.55..1.7: every piece's x is constant, so
// its derivative's coefficients are zero up to rounding. The flat-hull rule skips x (its faces
// are the constant), and y and z must still be exact on every piece, with the pieces run 8 to
// a call as lavapipe does. (A derivative of pure noise would bisect to the deepest level;
// the per-axis step budget stops it there and takes the hull's faces, so that it cannot use up
// llvmpipe's 65535 loop iterations a call and cut the other lanes' searches, docs/LAVAPIPE.md.
// No curve found here reaches that budget: these float coefficients keep one sign.)
TEST_F(CurveBoundsTest, a_noisy_axis_leaves_the_other_axes_and_pieces_exact) {
  gpu::BoundsPass pass(context());
  std::vector<Vec3> points;
  std::vector<double> weights;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.7 * i;
    points.emplace_back(5.0, 3.0 * std::cos(t), 2.0 * std::sin(1.3 * t));
    weights.push_back(i % 3 == 0 ? 1.0 : (i % 3 == 1 ? 0.55 : 1.7));
  }
  const NurbsCurve curve(3, points, weights, clamped_knots(3, points.size()));
  BoundsCase c;
  c.label = "plane x = 5, weights 0.55..1.7";
  c.pieces = std::make_unique<gpu::ResidentPieces>(
      gpu::ResidentPieces::nurbs(context(), curve, false, Vec3(0.0)));
  c.source = std::make_unique<gpu::CurveSource>(*c.pieces);
  c.bound = PiecesBound::nurbs(curve);
  ASSERT_GE(c.bound.piece_count(), 16u) << "two calls' worth of pieces";
  Report r;
  check(pass, c, r);
  EXPECT_EQ(r.violations, 0u) << r.first;
  std::printf(
      "[ measured ] noisy axis: %zu tight faces, %zu from the hull; outward %.3f, "
      "inward %.3f\n",
      r.faces, r.hull_faces, r.outward, r.inward);
}

TEST_F(CurveBoundsTest, bundled_tracks_and_the_world_frame) {
  gpu::BoundsPass pass(context());
  Report r;
  for (const auto& entry : fs::directory_iterator(fs::path(VKS_SOURCE_DIR) / "tracks")) {
    if (entry.path().extension() != ".json") continue;
    const Track track = load_track(entry.path());
    for (const Curve& curve : track.curves) {
      BoundsCase c;
      c.label = entry.path().filename().string() + " " + curve.name;
      if (const auto* n = curve.as<NurbsParams>()) {
        const NurbsCurve nurbs = make_nurbs(curve);
        c.pieces = std::make_unique<gpu::ResidentPieces>(
            gpu::ResidentPieces::nurbs(context(), nurbs, n->closed, Vec3(0.0)));
        c.bound = PiecesBound::nurbs(nurbs);
      } else if (const auto* cr = curve.as<CatmullRomAlpha>()) {
        c.points = std::make_unique<gpu::ResidentCurve>(
            context(), curve.points, gpu::ResidentOptions{PointRoles::Positions, Vec3(0.0)});
        c.pieces = std::make_unique<gpu::ResidentPieces>(
            gpu::ResidentPieces::catmull_rom(*c.points, cr->alpha, cr->closed));
        c.bound = PiecesBound::catmull_rom(curve.points, cr->alpha, cr->closed);
      } else {
        const CurveSpec spec = curve.uniform_spec();
        if (spec.basis == BasisType::Natural) continue;
        c.points = std::make_unique<gpu::ResidentCurve>(
            context(), curve.points, gpu::ResidentOptions{point_roles(spec.basis), Vec3(0.0)});
        c.source = std::make_unique<gpu::CurveSource>(*c.points, spec);
        c.bound = PiecesBound::bezier(Spline(curve.points, spec));
      }
      if (!c.source) c.source = std::make_unique<gpu::CurveSource>(*c.pieces);
      check(pass, c, r);
    }
  }
  EXPECT_EQ(r.violations, 0u) << r.first;
  std::printf("[ measured ] bundled tracks, %zu tight faces: outward %.3f, inward %.3f\n", r.faces,
              r.outward, r.inward);

  // The world frame: a unit circle 1e4 away, resident about its own local origin: the
  // world box is the origin plus the float box, the centre +- 1 to float resolution there.
  const Vec3 centre(1.0e4, -2.5e4, 300.0);
  const NurbsCurve circle = test::nurbs_circle(centre, 1.0);
  const gpu::ResidentPieces far = gpu::ResidentPieces::nurbs(context(), circle, false);
  const CurveBounds b = pass.bounds(far);
  for (int a = 0; a < 2; ++a) {
    EXPECT_NEAR(b.tight.lo[a], centre[a] - 1.0, 1e-5);
    EXPECT_NEAR(b.tight.hi[a], centre[a] + 1.0, 1e-5);
  }
  EXPECT_NEAR(b.tight.lo.z, centre.z, 1e-5);
}

}  // namespace
}  // namespace vks::gpu_test

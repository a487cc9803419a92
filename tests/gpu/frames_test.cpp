// Frames on the GPU (gpu::Framer) against the CPU reference (vks::curve_frames): the
// rotation-minimizing frame by parallel scan against the sequential double reflection, on
// every bundled track (tracks/, all kinds but Natural, whose tangents have a bound of their
// own) and every course track (VKS_USC_TRACKS), open and closed, the angle between the two
// normals within the first-order bound derived in docs/FRAMES.md ("The GPU's error"); and the
// Frenet frame with its zero-curvature fallback on a circle and a line.
#include "vkspline/gpu/frames.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <limits>
#include <string>
#include <vector>

#include "gpu_fixture.hpp"
#include "pieces_bound.hpp"
#include "vkspline/core/catmull_rom_param.hpp"
#include "vkspline/core/curve_frames.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;
constexpr double kU = 1.0 / (1 << 24);  // float32's unit roundoff
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

class FramesTest : public GpuTest {};

Vec3 vec(const float (&v)[3]) {
  return {v[0], v[1], v[2]};
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// One curve: the CPU pieces, the GPU's bound on them, and the GPU source's owners.
struct FrameCase {
  std::string name;
  std::vector<BezierPiece> pieces;
  bool closed = false;
  std::optional<PiecesBound> bound;
  std::unique_ptr<gpu::ResidentCurve> curve;
  std::unique_ptr<gpu::ResidentPieces> resident;
  CurveSpec spec;
  gpu::CurveSource source() const {
    return resident ? gpu::CurveSource(*resident) : gpu::CurveSource(*curve, spec);
  }
};

gpu::ResidentOptions at_world_origin() {
  gpu::ResidentOptions options;
  options.origin = Vec3(0.0);  // PiecesBound is the bound at the world origin
  return options;
}

// The curve `curve` of a track as a FrameCase; nullopt for a Natural curve (not bounded).
std::optional<FrameCase> case_of(gpu::Context& context, const Curve& curve, bool closed,
                                 const std::string& name) {
  FrameCase c;
  c.name = name + (closed ? " (closed)" : "");
  c.closed = closed;
  if (const auto* nurbs = curve.as<NurbsParams>()) {
    if (closed != nurbs->closed) return std::nullopt;
    const NurbsCurve n = make_nurbs(curve);
    c.pieces = bezier_pieces(n);
    c.bound = PiecesBound::nurbs(n);
    c.resident = std::make_unique<gpu::ResidentPieces>(
        gpu::ResidentPieces::nurbs(context, n, closed, Vec3(0.0)));
  } else if (const auto* cr = curve.as<CatmullRomAlpha>()) {
    c.pieces = polynomial_pieces(catmull_rom_segments(curve.points, cr->alpha, closed));
    c.bound = PiecesBound::catmull_rom(curve.points, cr->alpha, closed);
    c.curve = std::make_unique<gpu::ResidentCurve>(context, curve.points, at_world_origin());
    c.resident = std::make_unique<gpu::ResidentPieces>(
        gpu::ResidentPieces::catmull_rom(*c.curve, cr->alpha, closed));
  } else {
    c.spec = curve.uniform_spec();
    c.spec.closed = closed;
    if (c.spec.basis == BasisType::Natural) return std::nullopt;
    Spline spline(curve.points, c.spec);
    std::vector<Segment> segments;
    for (std::size_t k = 0; k < spline.segment_count(); ++k) segments.push_back(spline.bezier(k));
    c.pieces = polynomial_pieces(segments);
    c.bound = PiecesBound::bezier(spline);
    c.curve = std::make_unique<gpu::ResidentCurve>(context, curve.points, at_world_origin());
  }
  return c;
}

// m samples a piece at u = j / m (exact in float32), plus the end of an open curve; s by
// chords between the samples (any increasing s serves; this one is near the arc length).
std::vector<FrameParameter> samples_of(const FrameCase& c, int m, double* length) {
  std::vector<FrameParameter> out;
  Vec3 previous(0.0);
  double s = 0.0;
  auto add = [&](std::uint32_t k, double u) {
    const Vec3 p = piece_derivatives(c.pieces[k], u).d[0];
    if (!out.empty()) s += glm::length(p - previous);
    previous = p;
    out.push_back({k, u, s});
  };
  for (std::uint32_t k = 0; k < c.pieces.size(); ++k) {
    for (int j = 0; j < m; ++j) add(k, static_cast<double>(j) / m);
  }
  if (!c.closed) add(static_cast<std::uint32_t>(c.pieces.size() - 1), 1.0);
  *length = s + (c.closed ? glm::length(piece_derivatives(c.pieces[0], 0.0).d[0] - previous) : 0.0);
  // The GPU reads u and s as float32: the reference gets the same values.
  for (FrameParameter& p : out) {
    p.u = static_cast<float>(p.u);
    p.s = static_cast<float>(p.s);
  }
  return out;
}

// The bound on the angle between the GPU's and the CPU's RMF normal at every sample
// (docs/FRAMES.md, "The GPU's error"), from the pieces' bound on C and C'. Notation: t, a the
// reference (double) tangents and chord directions; the GPU's are within the angles tau_i,
// alpha_i of them; theta_i the angle between t_i-1 and t_i.
struct RmfBound {
  std::vector<double> angle;  // per sample; +inf where the derivation does not apply
  std::size_t unbounded = 0;  // samples whose bound is not below pi (vacuous)
};

// Two sides b, c (angles) of a spherical triangle from one vertex: its area (the holonomy of
// transport round it) is at most 2 atan(T_b T_c / (1 - T_b T_c)), T = tan(side / 2).
double triangle_area_bound(double b, double c) {
  const double t = std::tan(std::min(b, 3.0) / 2.0) * std::tan(std::min(c, 3.0) / 2.0);
  return t < 1.0 ? 2.0 * std::atan(t / (1.0 - t)) : kInf;
}

// The GPU's inputs to the steps as the reference knows them: positions x_i and unit tangents
// t_i (double); the GPU's are within dx_i (distance) and tau_i (angle) of them. Closed (wrap):
// entry n is the start again (piece 0, u = 0), the holonomy's step.
struct StepInputs {
  std::vector<Vec3> x, t;
  std::vector<double> dx, tau;
  bool wrap = false;
  double holonomy = 0.0;  // the CPU's
};

// From the pieces' derived bound (tests/gpu/pieces_bound.hpp): the end-to-end case.
StepInputs inputs_of(const FrameCase& c, std::span<const FrameParameter> samples,
                     const CurveFrames& cpu) {
  const std::size_t n = samples.size();
  StepInputs in;
  in.wrap = c.closed;
  in.holonomy = cpu.holonomy;
  const std::size_t entries = n + (in.wrap ? 1 : 0);
  in.x.resize(entries);
  in.t.resize(entries);
  in.dx.resize(entries);
  in.tau.resize(entries);
  auto fill = [&](std::size_t i, std::uint32_t k, double u) {
    const PiecesBound::Sample b = c.bound->at_parameter(k, static_cast<float>(u));
    const double speed = glm::length(b.derivative);
    const double dd = glm::length(b.derivative_bound);
    in.x[i] = b.position;
    in.t[i] = b.derivative / speed;
    in.dx[i] = glm::length(b.position_bound);
    // The direction of C'^ is within asin(|dC'| / |C'|) of C''s; the division by the float
    // length (5u a component) turns it by at most 5u more.
    in.tau[i] = dd < speed ? std::asin(dd / speed) + 5.0 * kU : kInf;
  };
  for (std::size_t i = 0; i < n; ++i) fill(i, samples[i].segment, samples[i].u);
  if (in.wrap) fill(n, 0, 0.0);
  return in;
}

// `reset` (the Frenet method): where reset[i] is finite, sample i is "set" to a normal within
// reset[i] of the CPU's; the twist chain restarts there (its twist: reset[i] + tau_i).
RmfBound rmf_bound(const StepInputs& in, const Vec3& up, std::uint64_t levels,
                   const std::vector<double>* reset = nullptr) {
  const std::size_t n = in.wrap ? in.x.size() - 1 : in.x.size();
  const bool wrap = in.wrap;
  const std::vector<Vec3>& x = in.x;
  const std::vector<Vec3>& t = in.t;
  const std::vector<double>& dx = in.dx;
  const std::vector<double>& tau = in.tau;

  // Per step i (from sample i - 1): sigma, the twist the inputs' errors cause (twist formula,
  // area terms), and rho, the step's own rounding (b's direction, the quaternion's).
  const double eps = 16.0 * kU;  // | |fl(v / length(v))| - 1 |
  const std::size_t steps = wrap ? n + 1 : n;
  std::vector<double> step(steps, 0.0);
  for (std::size_t i = 1; i < steps; ++i) {
    const Vec3 v1 = x[i] - x[i - 1];
    const double l1 = glm::length(v1);
    const double r1 = (dx[i] + dx[i - 1]) * (1.0 + kU) + kU * l1;
    if (!(r1 < l1) || !std::isfinite(tau[i]) || !std::isfinite(tau[i - 1])) {
      step[i] = kInf;
      continue;
    }
    const Vec3 a = v1 / l1;
    const double alpha = std::asin(r1 / l1) + 5.0 * kU;
    const Vec3& t0 = t[i - 1];
    const Vec3& t1 = t[i];
    const double theta = angle_between(t0, t1);
    // The twist of the step about the minimal rotation: phi = 2 atan(X), X = N / D.
    const double num = glm::dot(a, glm::cross(t1, t0));
    const double den = glm::dot(a, t0 + t1);
    const double dnum = alpha * (std::sin(theta) + tau[i - 1] + tau[i]) +
                        tau[i - 1] * (glm::length(glm::cross(t1, a)) + tau[i]) +
                        tau[i] * glm::length(glm::cross(a, t0));
    const double dden = alpha * (glm::length(t0 + t1) + tau[i - 1] + tau[i]) + tau[i - 1] + tau[i];
    if (!(den - dden > 0.0)) {
      step[i] = kInf;
      continue;
    }
    const double dX = (dnum + std::abs(num / den) * dden) / (den - dden);
    const double area =
        triangle_area_bound(theta, tau[i]) + triangle_area_bound(theta + tau[i], tau[i - 1]);
    const double sigma = 2.0 * dX + area;
    // Rounding: v2 = t1 - t_L, t_L = t0 - 2 (a . t0) a, b = v2 / |v2|.
    const Vec3 tl = t0 - 2.0 * glm::dot(a, t0) * a;
    const Vec3 v2 = t1 - tl;
    const double l2 = glm::length(v2);
    const Vec3 b = v2 / l2;
    const double dv = tau[i - 1] + tau[i] + 2.0 * alpha;  // |v2 of the GPU's inputs - v2|
    const double db = std::asin(std::min(1.0, dv / l2));
    const double c1 = (glm::length(t1 + tl) + dv) / 2.0;
    const double c0 = glm::length(glm::cross(t0, b)) + tau[i - 1] + db;
    const double ca = glm::length(glm::cross(a, b)) + alpha + db;
    const double cube = std::pow(1.0 + eps, 3.0) - 1.0;
    const double p_perp = eps * (c1 + c0) + 2.0 * cube * ca + 11.0 * kU;
    const double p = 2.0 * eps + 2.0 * cube + 11.0 * kU;
    const double room = l2 - dv - p;
    if (!(room > 0.0)) {
      step[i] = kInf;
      continue;
    }
    const double rho = 2.0 * (std::atan(p_perp / room) + 5.0 * kU) + 20.0 * kU;
    step[i] = sigma + rho + 1e-14;  // + the double reference's own rounding
  }
  // The first normal: up made perpendicular to t0. |P_t up - P_t' up| <= 2 |t - t'|, so the
  // exact normal of the GPU's t0 is within asin(2 tau_0 / sin(up, t0)) of the CPU's; the
  // alignment M_0 (t0 onto the GPU's) adds tau_0 to the twist; the GPU's rounding (4u on
  // up - (up . t) t, 5u the division) adds 4u / sin + 5u.
  const double sin0 = glm::length(glm::cross(up, t[0]));
  double carried = kInf;
  if (sin0 > 2.0 * tau[0] + 1e-5) {
    carried = std::asin(std::min(1.0, 2.0 * tau[0] / sin0)) + tau[0] + 4.0 * kU / sin0 + 5.0 * kU;
  }
  // The scan: each composition (a quaternion product or rotation of n, then the division by
  // the norm) moves the result by at most 26u of angle; prefix i is a tree of i compositions
  // plus at most kItems + log2(64) + 1 with the identity a level.
  const double per_combine = 26.0 * kU;
  const double depth = static_cast<double>(levels) * (VKS_FRAMES_SCAN_ITEMS + 6 + 1);
  // The GPU's carried normal v is within psi of the CPU's N_i (which is within tau_i of the
  // plane perpendicular to the GPU's tangent); the final Gram-Schmidt projects v on that plane:
  // the longitude difference is at most psi / cos(e*), e* the largest elevation on the arc from
  // v to N_i, then N_i's own elevation tau_i and the projection's rounding 16u.
  auto projected = [&](double psi, double tau_i) {
    const double e = psi + tau_i;
    if (!(e < 1.5) || !(psi < 1.5)) return kInf;
    const double sin_star = std::sin(e) / std::cos(psi / 2.0);
    if (!(sin_star < 1.0)) return kInf;
    return psi / std::cos(std::asin(sin_star)) + tau_i + 16.0 * kU;
  };
  RmfBound out;
  out.angle.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (reset && std::isfinite((*reset)[i])) {
      carried = (*reset)[i] + tau[i];
      out.angle[i] = (*reset)[i];
      continue;
    }
    carried += step[i];
    out.angle[i] =
        projected(carried + (static_cast<double>(i) + depth) * per_combine + tau[i], tau[i]);
  }
  if (wrap) {
    // The holonomy h: the signed angle about the GPU's t0 from its n0 to the end normal (the
    // last sample carried one more step, projected on t0's plane); both ends are within their
    // bounds of M_0 applied to the CPU's (+ tau_0 each), atan2's arguments round by 8u. Each
    // normal is then turned by -h s / L: |dh| + 11u |h| (s / L, cos and sin), about the GPU's
    // tangent instead of the CPU's (a commutator with M_i: 2 tau_i), Gram-Schmidt 24u.
    const double end = projected(
        carried + step[n] + (static_cast<double>(n) + depth) * per_combine + tau[n], tau[0]);
    const double dh = out.angle[0] + end + 2.0 * tau[0] + 8.0 * kU;
    for (std::size_t i = 0; i < n; ++i) {
      out.angle[i] += dh + 11.0 * kU * std::abs(in.holonomy) + 2.0 * tau[i] + 24.0 * kU;
    }
  }
  for (double& b : out.angle) {
    if (!(b < kPi)) {
      b = kInf;
      ++out.unbounded;
    }
  }
  return out;
}

// The levels of the scan of `total` elements (frames.cpp's).
std::uint64_t scan_levels(std::uint64_t total) {
  std::uint64_t levels = 1;
  for (std::uint64_t k = total; k > VKS_FRAMES_SCAN_BLOCK;
       k = (k + VKS_FRAMES_SCAN_BLOCK - 1) / VKS_FRAMES_SCAN_BLOCK) {
    ++levels;
  }
  return levels;
}

struct Report {
  double worst_units = 0.0;
  double worst_angle = 0.0;
  std::string worst_case;
  std::size_t samples = 0;
  std::size_t unbounded = 0;   // samples where the bound is vacuous (not below pi)
  double largest_bound = 0.0;  // the largest finite bound
};

void check_rmf(gpu::Framer& framer, FrameCase& c, int m, Report& report) {
  double length = 0.0;
  const std::vector<FrameParameter> samples = samples_of(c, m, &length);
  CurveFrameOptions options;
  const CurveFrames cpu = curve_frames(c.pieces, c.closed, samples, length, options);
  const auto points = gpu::spaced_points(samples);
  const gpu::FrameBuffer frames = framer.frames(c.source(), points, length, options);
  EXPECT_EQ(frames.origin(), Vec3(0.0));
  const std::vector<gpu::GpuFrame> gpu = frames.read();
  ASSERT_EQ(gpu.size(), samples.size());
  const RmfBound rmf =
      rmf_bound(inputs_of(c, samples, cpu), options.up, scan_levels(samples.size() + 1));
  const std::vector<double>& bound = rmf.angle;
  ASSERT_EQ(bound.size(), samples.size());
  double worst = 0.0, worst_angle = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double angle = angle_between(vec(gpu[i].normal), cpu.samples[i].normal);
    EXPECT_LE(angle, bound[i]) << c.name << " sample " << i;
    EXPECT_NEAR(
        glm::length(vec(gpu[i].binormal) - glm::cross(vec(gpu[i].tangent), vec(gpu[i].normal))),
        0.0, 1e-5);
    worst_angle = std::max(worst_angle, angle);
    if (std::isfinite(bound[i])) {
      worst = std::max(worst, angle / bound[i]);
      largest = std::max(largest, bound[i]);
    }
  }
  std::printf(
      "%-32s %6zu samples (%zu unbounded): worst angle %.3g rad, %.4f of the bound (largest "
      "bound %.3g)\n",
      c.name.c_str(), samples.size(), rmf.unbounded, worst_angle, worst, largest);
  report.samples += samples.size();
  report.unbounded += rmf.unbounded;
  report.largest_bound = std::max(report.largest_bound, largest);
  if (worst > report.worst_units) {
    report.worst_units = worst;
    report.worst_case = c.name;
  }
  report.worst_angle = std::max(report.worst_angle, worst_angle);
}

// ---- The Frenet frame ----------------------------------------------------------------------
//
// C'' of piece_derivatives.glsl by running error analysis: each value of its arithmetic is
// carried as the reference (double, on the reference pieces) and a bound on the GPU's
// distance from it, per coordinate; + - * round by at most u of the result, a division by 5u
// (pieces_bound.hpp's rules), s = fl(1 - u) within u s of 1 - u; the pieces start within
// PiecesBound::piece_error, C and C' within its sample bounds.
struct Tracked {
  Vec4 v{0.0};
  Vec4 e{0.0};
};

Vec4 magnitude(const Tracked& x) {
  return glm::abs(x.v) + x.e;
}

// s x + u y with s = 1 - u carried within ds.
Tracked lerp(double s, double ds, double u, const Tracked& x, const Tracked& y) {
  Tracked out;
  out.v = s * x.v + u * y.v;
  out.e = s * x.e + ds * magnitude(x) + u * y.e +
          2.0 * kU * ((s + ds) * magnitude(x) + u * magnitude(y));
  return out;
}

Tracked minus(const Tracked& x, const Tracked& y) {
  Tracked out;
  out.v = x.v - y.v;
  out.e = x.e + y.e + kU * (glm::abs(out.v) + x.e + y.e);
  return out;
}

Tracked scaled(double k, const Tracked& x) {  // k an exact small integer
  Tracked out;
  out.v = k * x.v;
  out.e = k * x.e + kU * k * magnitude(x);
  return out;
}

// |C''^ - C''| of the GPU at (piece k, u) (a Euclidean bound) and the reference C''.
struct SecondBound {
  Vec3 value{0.0};
  double error = 0.0;
};

SecondBound second_derivative_bound(const PiecesBound& bound, std::size_t k, float u_float) {
  const int p = bound.degree();
  const double u = u_float;
  const double s = 1.0 - u;
  const double ds = kU * s;
  std::vector<Tracked> d(static_cast<std::size_t>(p) + 1);
  for (int j = 0; j <= p; ++j) d[j] = {bound.piece(k)[j], bound.piece_error(k)};
  for (int r = 1; r + 3 <= p; ++r) {
    for (int i = 0; i + r <= p; ++i) d[i] = lerp(s, ds, u, d[i], d[i + 1]);
  }
  const int m = std::min(p, 3);
  const double pd = p;
  Tracked a1, a2, w;
  if (m == 3) {
    const Tracked e0 = lerp(s, ds, u, d[0], d[1]);
    const Tracked e1 = lerp(s, ds, u, d[1], d[2]);
    const Tracked e2 = lerp(s, ds, u, d[2], d[3]);
    a2 = scaled(pd * (pd - 1.0), minus(minus(e2, e1), minus(e1, e0)));
    const Tracked f0 = lerp(s, ds, u, e0, e1);
    const Tracked f1 = lerp(s, ds, u, e1, e2);
    a1 = scaled(pd, minus(f1, f0));
    w = lerp(s, ds, u, f0, f1);
  } else if (m == 2) {
    a2 = scaled(pd * (pd - 1.0), minus(minus(d[2], d[1]), minus(d[1], d[0])));
    const Tracked f0 = lerp(s, ds, u, d[0], d[1]);
    const Tracked f1 = lerp(s, ds, u, d[1], d[2]);
    a1 = scaled(pd, minus(f1, f0));
    w = lerp(s, ds, u, f0, f1);
  } else {
    return {};  // degree 1: C'' = 0 exactly, the Frenet frame is nowhere defined
  }
  const PiecesBound::Sample c = bound.at_parameter(k, u_float);
  const double ec = glm::length(c.position_bound), ec1 = glm::length(c.derivative_bound);
  // c2 = (a2.xyz - a2.w c - 2 a1.w c1) / w (Euclidean from here: each term's bound as a length).
  const Vec3 A(a2.v);
  const Vec3 B = a2.v.w * c.position;
  const Vec3 C = 2.0 * a1.v.w * c.derivative;
  const double eA = glm::length(Vec3(a2.e));
  const double eB = std::abs(a2.v.w) * ec + a2.e.w * (glm::length(c.position) + ec) +
                    kU * (glm::length(B) + a2.e.w * (glm::length(c.position) + ec));
  const double eC = 2.0 * (std::abs(a1.v.w) * ec1 + a1.e.w * (glm::length(c.derivative) + ec1)) +
                    kU * (glm::length(C) + 2.0 * a1.e.w * (glm::length(c.derivative) + ec1));
  const Vec3 num = A - B - C;
  // The two subtractions round by u of their results, each at most |A| + |B| + |C| + errors.
  const double e_num =
      eA + eB + eC +
      2.0 * kU * std::sqrt(3.0) * (glm::length(A) + glm::length(B) + glm::length(C) + eA + eB + eC);
  const double wv = w.v.w, ew = w.e.w;
  SecondBound out;
  out.value = num / wv;
  if (!(wv - ew > 0.0)) {
    out.error = kInf;
    return out;
  }
  out.error = (e_num + glm::length(out.value) * ew) / (wv - ew) + 5.0 * kU * glm::length(out.value);
  return out;
}

// The Frenet normal's bound at every sample where the CPU's Frenet frame is defined and the
// GPU's must be too (reset[i], +inf elsewhere), and which samples are excluded: those whose
// |C' x C''| is within a factor kNearFactor of the zero-curvature threshold, or within the
// derived error of the two sides of the test (the GPU may decide either way there), and the
// non-Frenet samples after them up to the next Frenet sample (their continuation may start
// from either decision).
constexpr double kNearFactor = 2.0;

struct FrenetBound {
  std::vector<double> reset;   // the set normal's bound, +inf where not a Frenet sample
  std::vector<bool> excluded;  // not compared
  std::size_t near = 0;        // excluded: near the threshold
  std::size_t after = 0;       // excluded: continuing from a near sample
};

FrenetBound frenet_bound(const FrameCase& c, std::span<const FrameParameter> samples,
                         const StepInputs& in, double length, double eps) {
  const std::size_t n = samples.size();
  FrenetBound out;
  out.reset.assign(n, kInf);
  out.excluded.assign(n, false);
  bool tainted = false;
  for (std::size_t i = 0; i < n; ++i) {
    const PieceDerivatives d = piece_derivatives(c.pieces[samples[i].segment], samples[i].u);
    const SecondBound c2 =
        second_derivative_bound(*c.bound, samples[i].segment, static_cast<float>(samples[i].u));
    const PiecesBound::Sample b =
        c.bound->at_parameter(samples[i].segment, static_cast<float>(samples[i].u));
    const double d1 = glm::length(d.d[1]), d2 = glm::length(d.d[2]);
    const double e1 = glm::length(b.derivative_bound), e2 = c2.error;
    const double cross = glm::length(glm::cross(d.d[1], d.d[2]));
    const double threshold = eps * d1 * std::max(d2, d1 * d1 / length);
    // The GPU's two sides: |C' x C''| within e1 |C''| + |C'| e2 + e1 e2 + 4u |C'||C''| (the
    // cross product's rounding, length's), the threshold within its inputs' change + 8u.
    const double e_cross = e1 * (d2 + e2) + d1 * e2 + 4.0 * kU * (d1 + e1) * (d2 + e2);
    const double e_threshold =
        eps * ((d1 + e1) * std::max(d2 + e2, (d1 + e1) * (d1 + e1) / length) * (1.0 + 8.0 * kU)) -
        threshold;
    const bool near = (cross > threshold / kNearFactor && cross < threshold * kNearFactor) ||
                      std::abs(cross - threshold) <= e_cross + e_threshold || !std::isfinite(e2);
    const bool defined = frenet_defined(d.d[1], d.d[2], length, eps);
    if (near) {
      out.excluded[i] = true;
      ++out.near;
      tainted = true;
      continue;
    }
    if (defined) {
      tainted = false;
      // N = unit(C'' - (C'' . t) t): the part moves by |dC''| + 2 |C''| |dt| (the projection's
      // change, |dt| <= tau) + 5u |C''| (dot, product, subtraction); the division 5u; the
      // final Gram-Schmidt 16u.
      const Vec3 t = d.d[1] / d1;
      const double perp = glm::length(d.d[2] - glm::dot(d.d[2], t) * t);
      const double dp = e2 + 2.0 * (d2 + e2) * in.tau[i] + 5.0 * kU * (d2 + e2);
      out.reset[i] = dp < perp ? std::asin(dp / perp) + 5.0 * kU + 16.0 * kU : kInf;
    } else if (tainted) {
      out.excluded[i] = true;
      ++out.after;
    }
  }
  return out;
}

struct FrenetReport {
  std::size_t samples = 0, frenet = 0, compared = 0, near = 0, after = 0, unbounded = 0;
  double worst_units = 0.0, worst_angle = 0.0, largest_bound = 0.0;
  std::string worst_case;
};

// The Frenet frames of case c on the GPU against the CPU: flags equal wherever not excluded,
// normals within the bound (rmf_bound restarted at every Frenet sample).
void check_frenet(gpu::Framer& framer, FrameCase& c, int m, FrenetReport& report,
                  double zero_curvature = CurveFrameOptions{}.zero_curvature,
                  std::vector<gpu::GpuFrame>* gpu_out = nullptr,
                  std::vector<bool>* compared_out = nullptr, CurveFrames* cpu_out = nullptr) {
  double length = 0.0;
  const std::vector<FrameParameter> samples = samples_of(c, m, &length);
  CurveFrameOptions options;
  options.method = CurveFrameMethod::Frenet;
  options.zero_curvature = zero_curvature;
  const CurveFrames cpu = curve_frames(c.pieces, c.closed, samples, length, options);
  const std::vector<gpu::GpuFrame> gpu =
      framer.frames(c.source(), gpu::spaced_points(samples), length, options).read();
  ASSERT_EQ(gpu.size(), samples.size());
  StepInputs in = inputs_of(c, samples, cpu);
  in.wrap = false;  // the Frenet method has no holonomy step
  in.x.resize(samples.size());
  in.t.resize(samples.size());
  in.dx.resize(samples.size());
  in.tau.resize(samples.size());
  const FrenetBound fb = frenet_bound(c, samples, in, length, options.zero_curvature);
  const RmfBound bound = rmf_bound(in, options.up, scan_levels(samples.size()), &fb.reset);
  double worst = 0.0, worst_angle = 0.0, largest = 0.0;
  std::size_t compared = 0, unbounded = 0, frenet = 0;
  if (compared_out) compared_out->assign(samples.size(), false);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (fb.excluded[i]) continue;
    EXPECT_EQ(gpu[i].frenet != 0u, cpu.samples[i].frenet) << c.name << " sample " << i;
    frenet += cpu.samples[i].frenet ? 1 : 0;
    if (!std::isfinite(bound.angle[i])) {
      ++unbounded;
      continue;
    }
    ++compared;
    if (compared_out) (*compared_out)[i] = true;
    const double angle = angle_between(vec(gpu[i].normal), cpu.samples[i].normal);
    EXPECT_LE(angle, bound.angle[i]) << c.name << " sample " << i;
    worst = std::max(worst, angle / bound.angle[i]);
    worst_angle = std::max(worst_angle, angle);
    largest = std::max(largest, bound.angle[i]);
  }
  std::printf(
      "%-32s %6zu samples (%zu Frenet, %zu compared; excluded: %zu near the threshold, %zu "
      "after; %zu unbounded): worst %.3g rad, %.4f of the bound (largest %.3g)\n",
      c.name.c_str(), samples.size(), frenet, compared, fb.near, fb.after, unbounded, worst_angle,
      worst, largest);
  report.samples += samples.size();
  report.frenet += frenet;
  report.compared += compared;
  report.near += fb.near;
  report.after += fb.after;
  report.unbounded += unbounded;
  report.worst_angle = std::max(report.worst_angle, worst_angle);
  report.largest_bound = std::max(report.largest_bound, largest);
  if (worst > report.worst_units) {
    report.worst_units = worst;
    report.worst_case = c.name;
  }
  if (gpu_out) *gpu_out = gpu;
  if (cpu_out) *cpu_out = cpu;
}

std::vector<fs::path> track_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(VKS_SOURCE_DIR) / "tracks")) {
    if (e.path().extension() == ".json") out.push_back(e.path());
  }
  const fs::path course = fs::path(VKS_USC_TRACKS) / "splines";
  if (fs::is_directory(course)) {
    for (const auto& e : fs::directory_iterator(course)) {
      if (e.path().extension() == ".sp") out.push_back(e.path());
    }
  } else if (running_in_ci()) {
    ADD_FAILURE() << "CI=true and the course tracks are missing: " << course;
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST_F(FramesTest, gpu_rmf_matches_the_cpu_within_the_derived_bound_on_every_track) {
  gpu::Framer framer(context());
  Report report;
  for (const fs::path& file : track_files()) {
    const Track track = load_track(file);
    for (const Curve& curve : track.curves) {
      for (const bool closed : {false, true}) {
        std::optional<FrameCase> c;
        try {
          c = case_of(context(), curve, closed, file.filename().string() + " " + curve.name);
        } catch (const SplineError&) {
          continue;  // too few points for this form
        }
        if (!c) continue;
        check_rmf(framer, *c, 8, report);
      }
    }
  }
  std::printf(
      "RMF, GPU against CPU: %zu samples (%zu unbounded), worst angle %.3g rad, worst %.4f of "
      "the bound (%s), largest bound %.3g rad\n",
      report.samples, report.unbounded, report.worst_angle, report.worst_units,
      report.worst_case.c_str(), report.largest_bound);
  EXPECT_GT(report.samples - report.unbounded, 1000u);
}

TEST_F(FramesTest, gpu_frenet_matches_the_cpu_within_the_derived_bound_on_every_track) {
  gpu::Framer framer(context());
  FrenetReport report;
  for (const fs::path& file : track_files()) {
    const Track track = load_track(file);
    for (const Curve& curve : track.curves) {
      for (const bool closed : {false, true}) {
        std::optional<FrameCase> c;
        try {
          c = case_of(context(), curve, closed, file.filename().string() + " " + curve.name);
        } catch (const SplineError&) {
          continue;  // too few points for this form
        }
        if (!c) continue;
        check_frenet(framer, *c, 8, report);
      }
    }
  }
  std::printf(
      "Frenet, GPU against CPU: %zu samples, %zu Frenet; %zu compared, worst angle %.3g rad, "
      "worst %.4f of the bound (%s), largest bound %.3g rad; excluded %zu near the threshold "
      "and %zu after them, %zu unbounded\n",
      report.samples, report.frenet, report.compared, report.worst_angle, report.worst_units,
      report.worst_case.c_str(), report.largest_bound, report.near, report.after, report.unbounded);
  EXPECT_GT(report.compared, 1000u);
  EXPECT_GT(report.frenet, 1000u);
}

// The zero-curvature switch: a bend in the xy plane, a straight stretch along x (four
// collinear control points: the uniform B-spline is exactly straight there, C'' = 0), a bend
// in the xz plane. On the straight stretch the Frenet frame is undefined on both sides and the
// frame continues the last defined Frenet frame (the RMF from it); after it the second bend's
// Frenet frame takes over. zero_curvature 1e-2: the threshold (eps |C'|^3 / L on the straight
// stretch, 1.4e-3 here) then stands well clear of the derived bound on the GPU's C'' (about
// 2e-5 here; with the default 1e-4 the straight samples could go either way and are excluded).
TEST_F(FramesTest, gpu_frenet_continues_the_last_defined_frame_over_a_straight_stretch) {
  Curve curve;
  curve.name = "bend, straight, bend";
  curve.points = {{-2.0, 3.0, 0.0}, {-2.0, 1.0, 0.0}, {-1.0, 0.0, 0.0},
                  {0.0, 0.0, 0.0},  {1.0, 0.0, 0.0},  {2.0, 0.0, 0.0},
                  {3.0, 0.0, 0.0},  {4.0, 0.0, 1.0},  {4.0, 0.0, 3.0}};
  curve.kind = UniformCubic{};
  gpu::Framer framer(context());
  auto c = case_of(context(), curve, false, curve.name);
  ASSERT_TRUE(c);
  FrenetReport report;
  std::vector<gpu::GpuFrame> gpu;
  std::vector<bool> compared;
  CurveFrames cpu;
  check_frenet(framer, *c, 16, report, 1e-2, &gpu, &compared, &cpu);
  ASSERT_EQ(gpu.size(), cpu.samples.size());
  EXPECT_EQ(report.near + report.after + report.unbounded, 0u);
  // The straight samples (control points all on the x axis: C'' = 0 exactly), the last Frenet
  // sample before them (in the first bend) and the Frenet samples after them (the second bend).
  std::size_t straight = 0, last_frenet = 0, after = 0;
  Vec3 carried(0.0);  // the CPU's RMF continuation of the last Frenet frame, step by step
  for (std::size_t i = 0; i < cpu.samples.size(); ++i) {
    const FrameSample& f = cpu.samples[i];
    if (i > 0) {
      const FrameSample& b = cpu.samples[i - 1];
      carried = double_reflection(b.position, b.tangent, f.position, f.tangent, carried);
    }
    if (f.frenet) carried = f.normal;
    if (f.position.x > 0.05 && f.position.x < 1.95 && std::abs(f.position.y) < 1e-12 &&
        std::abs(f.position.z) < 1e-12) {
      ++straight;
      EXPECT_FALSE(f.frenet) << i;
      EXPECT_EQ(gpu[i].frenet, 0u) << i;
      EXPECT_TRUE(compared[i]) << i;  // against the CPU, within the derived bound
      EXPECT_LT(angle_between(f.normal, carried), 1e-12) << i;
    } else if (f.frenet && straight == 0) {
      last_frenet = i;
    } else if (f.frenet) {
      ++after;
    }
  }
  EXPECT_GT(straight, 10u);
  EXPECT_GT(last_frenet, 0u);
  EXPECT_GT(after, 10u);
  // The continuation is not the second bend's frame: the first bend's normal lies in the xy
  // plane, the second's in the xz plane.
  EXPECT_LT(std::abs(cpu.samples[last_frenet].normal.z), 1e-9);
  EXPECT_LT(std::abs(cpu.samples.back().normal.y), 1e-9);
  EXPECT_GT(std::abs(cpu.samples.back().normal.z), 0.1);
}

// The zero-curvature rule's second half: an arc whose curvature (about 3e-4) is under a tenth
// of eps / L (zero_curvature 1e-2, L about 5) is straight for the Frenet frame, though the
// angle between C' and C'' is large: undefined everywhere on both sides (the frame is the
// RMF from `up`), none near the threshold.
TEST_F(FramesTest, gpu_frenet_is_undefined_on_an_arc_flatter_than_the_length_rule) {
  Curve curve;
  curve.name = "flat arc";
  for (int i = 0; i <= 6; ++i) {
    const double x = i;
    curve.points.emplace_back(x, -1.5e-4 * x * (6.0 - x), 0.0);
  }
  curve.kind = UniformCubic{};
  gpu::Framer framer(context());
  auto c = case_of(context(), curve, false, curve.name);
  ASSERT_TRUE(c);
  FrenetReport report;
  std::vector<gpu::GpuFrame> gpu;
  std::vector<bool> compared;
  CurveFrames cpu;
  check_frenet(framer, *c, 16, report, 1e-2, &gpu, &compared, &cpu);
  EXPECT_EQ(report.near + report.after + report.unbounded, 0u);
  EXPECT_EQ(report.frenet, 0u);
  EXPECT_EQ(report.compared, cpu.samples.size());
  for (const FrameSample& f : cpu.samples) EXPECT_GT(f.curvature, 1e-4);
}

// Host samples get the CPU reference's checks: a segment past the curve, a u outside [0, 1]
// (NaN too) or a non-finite s is refused naming the sample, before anything is uploaded; a
// valid list runs.
TEST_F(FramesTest, host_samples_off_the_curve_are_refused) {
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(i, 0.3 * i * i, 0.1 * i);
  const gpu::ResidentCurve resident(context(), points);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const gpu::CurveSource source(resident, spec);
  gpu::Framer framer(context());
  const std::vector<FrameParameter> good = {{0, 0.0, 0.0}, {2, 0.5, 3.0}, {4, 1.0, 9.0}};
  EXPECT_EQ(framer.frames(source, gpu::spaced_points(good), 10.0).count(), good.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const FrameParameter bad : {FrameParameter{5, 0.5, 4.0}, FrameParameter{1, 1.5, 4.0},
                                   FrameParameter{1, nan, 4.0}, FrameParameter{1, 0.5, nan}}) {
    std::vector<FrameParameter> samples = good;
    samples[1] = bad;
    const std::uint64_t uploaded = context().bytes_uploaded();
    try {
      framer.frames(source, gpu::spaced_points(samples), 10.0);
      ADD_FAILURE() << "sample (" << bad.segment << ", " << bad.u << ", " << bad.s << ") accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::BadInput);
      EXPECT_NE(std::string(e.what()).find("sample 1"), std::string::npos) << e.what();
    }
    EXPECT_EQ(context().bytes_uploaded(), uploaded) << "refused before the upload";
  }
}

// The scan on its own: enough samples for three levels (> 256^2) on a loop-shaped open
// uniform cubic; the reference is the CPU's sequential double reflection on the GPU's own
// positions and tangents (read back from the frames), so the inputs' errors vanish (dx = tau
// = 0) and the bound is the steps' and the scan's rounding alone. The end-to-end comparison
// (the pieces' bound) runs too and is reported.
TEST_F(FramesTest, multi_level_scan_matches_the_sequential_steps_within_the_rounding_bound) {
  std::vector<Vec3> points;
  for (int i = 0; i < 40; ++i) {
    const double a = 2.0 * kPi * i / 40;
    points.emplace_back(20.0 * std::cos(a), 12.0 * std::sin(a), 4.0 * std::sin(3.0 * a));
  }
  Curve curve;
  curve.name = "loop";
  curve.points = points;
  curve.kind = UniformCubic{};
  gpu::Framer framer(context());
  auto c = case_of(context(), curve, false, "multi-level loop");
  ASSERT_TRUE(c);
  Report report;
  check_rmf(framer, *c, 1800, report);  // 66601 samples: three levels

  double length = 0.0;
  const std::vector<FrameParameter> samples = samples_of(*c, 1800, &length);
  const std::size_t n = samples.size();
  ASSERT_EQ(scan_levels(n), 3u);
  const CurveFrameOptions options;
  const std::vector<gpu::GpuFrame> gpu =
      framer.frames(c->source(), gpu::spaced_points(samples), length, options).read();
  StepInputs in;
  in.dx.assign(n, 0.0);
  in.tau.assign(n, 0.0);
  for (const gpu::GpuFrame& f : gpu) {
    in.x.push_back(vec(f.position));
    in.t.push_back(glm::normalize(vec(f.tangent)));
  }
  const RmfBound bound = rmf_bound(in, options.up, scan_levels(n));
  EXPECT_EQ(bound.unbounded, 0u);
  Vec3 r = first_normal(in.t[0], options.up);
  double worst = 0.0, worst_angle = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) r = double_reflection(in.x[i - 1], in.t[i - 1], in.x[i], in.t[i], r);
    const double angle = angle_between(vec(gpu[i].normal), r);
    ASSERT_LE(angle, bound.angle[i]) << "sample " << i;
    worst = std::max(worst, angle / bound.angle[i]);
    worst_angle = std::max(worst_angle, angle);
    largest = std::max(largest, bound.angle[i]);
  }
  // Well below pi: a wrong composition order (the scan's rotations do not commute) fails it.
  EXPECT_LT(largest, 0.5);
  std::printf(
      "multi-level scan on the GPU's own samples: %zu samples, worst angle %.3g rad, %.4f of "
      "the bound (largest bound %.3g rad)\n",
      n, worst_angle, worst, largest);
}

}  // namespace
}  // namespace vks::gpu_test

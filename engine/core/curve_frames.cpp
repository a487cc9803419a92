#include "vkspline/core/curve_frames.hpp"

#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "vkspline/core/error.hpp"

namespace vks {
namespace {

// `v` without its component along the unit `axis`, normalized; zero if v is parallel to it.
Vec3 perpendicular_unit(const Vec3& v, const Vec3& axis, double* length_out = nullptr) {
  const Vec3 p = v - glm::dot(v, axis) * axis;
  const double length = glm::length(p);
  if (length_out) *length_out = length;
  return length > 0.0 ? p / length : Vec3(0.0);
}

Vec3 least_parallel_axis(const Vec3& direction) {
  const Vec3 magnitude = glm::abs(direction);
  if (magnitude.x <= magnitude.y && magnitude.x <= magnitude.z) return {1.0, 0.0, 0.0};
  if (magnitude.y <= magnitude.z) return {0.0, 1.0, 0.0};
  return {0.0, 0.0, 1.0};
}

// Unit vector v rotated about the unit axis (v perpendicular to it) by angle, right-handed.
Vec3 rotated_about(const Vec3& v, const Vec3& axis, double angle) {
  if (angle == 0.0) return v;
  return perpendicular_unit(std::cos(angle) * v + std::sin(angle) * glm::cross(axis, v), axis);
}

double signed_angle(const Vec3& a, const Vec3& b, const Vec3& axis) {
  return std::atan2(glm::dot(axis, glm::cross(a, b)), glm::dot(a, b));
}

Vec3 reflect(const Vec3& x, const Vec3& v, double vv) {
  return x - (2.0 / vv) * glm::dot(v, x) * v;
}

// Where C' vanishes the direction of travel is +C'' (just after a cusp); failing that +x.
Vec3 unit_tangent(const PieceDerivatives& d) {
  const double speed = glm::length(d.d[1]);
  if (speed > 0.0) return d.d[1] / speed;
  const double bend = glm::length(d.d[2]);
  if (bend > 0.0) return d.d[2] / bend;
  return {1.0, 0.0, 0.0};
}

struct Point {
  Vec3 position;
  Vec3 tangent;
};

// One double-reflection step (Wang et al. 2008, Algorithm 1) of the normal r from a to b.
// Where the samples coincide (v1 = 0) the first reflection is the one along a's tangent, so
// the step is the least rotation from one tangent to the other; where the reflected tangent
// already is b's (v2 = 0, only at a cusp reversal) the step is the identity (as on the GPU,
// whose steps must be rotations), the normal then only made perpendicular to b's tangent.
Vec3 double_reflection_step(const Point& a, const Point& b, const Vec3& r) {
  Vec3 v1 = b.position - a.position;
  double c1 = glm::dot(v1, v1);
  if (!(c1 > 0.0)) {
    v1 = a.tangent;
    c1 = 1.0;
  }
  const Vec3 r_l = reflect(r, v1, c1);
  const Vec3 t_l = reflect(a.tangent, v1, c1);
  const Vec3 v2 = b.tangent - t_l;
  const double c2 = glm::dot(v2, v2);
  const Vec3 next = c2 > 0.0 ? reflect(r_l, v2, c2) : r;
  // Reflections keep lengths and angles exactly in real arithmetic; one Gram-Schmidt step
  // removes the rounding.
  double length = 0.0;
  const Vec3 out = perpendicular_unit(next, b.tangent, &length);
  return length > 1e-12 ? out : perpendicular_unit(r, b.tangent);
}

}  // namespace

Vec3 double_reflection(const Vec3& x0, const Vec3& t0, const Vec3& x1, const Vec3& t1,
                       const Vec3& r) {
  return double_reflection_step(Point{x0, t0}, Point{x1, t1}, r);
}

PieceDerivatives piece_derivatives(const BezierPiece& piece, double u) {
  const std::vector<Vec3> d = rational_bezier_derivatives(piece.points, u, 3);
  return PieceDerivatives{{d[0], d[1], d[2], d[3]}};
}

CurvatureTorsion curvature_torsion(const Vec3& d1, const Vec3& d2, const Vec3& d3) {
  const Vec3 c = glm::cross(d1, d2);
  const double cc = glm::dot(c, c);
  const double speed = glm::length(d1);
  CurvatureTorsion out;
  if (!(cc > 0.0) || !(speed > 0.0)) return out;
  out.curvature = std::sqrt(cc) / (speed * speed * speed);
  out.torsion = glm::dot(c, d3) / cc;
  return out;
}

bool frenet_defined(const Vec3& d1, const Vec3& d2, double length, double eps) {
  const double speed = glm::length(d1);
  const double cross = glm::length(glm::cross(d1, d2));
  return cross > eps * speed * std::max(glm::length(d2), speed * speed / length);
}

Vec3 first_normal(const Vec3& t0, const Vec3& up, bool* fallback) {
  double perpendicular = 0.0;
  Vec3 n0 = perpendicular_unit(up, t0, &perpendicular);
  const bool fell_back = !(perpendicular >= 1e-6 * glm::length(up));
  if (fell_back) n0 = perpendicular_unit(least_parallel_axis(t0), t0);
  if (fallback) *fallback = fell_back;
  return n0;
}

CurveFrames curve_frames(std::span<const BezierPiece> pieces, bool closed,
                         std::span<const FrameParameter> samples, double length,
                         const CurveFrameOptions& options) {
  if (pieces.empty()) throw_bad_input("curve_frames: the curve has no pieces");
  if (samples.empty()) throw_bad_input("curve_frames: no samples to evaluate the frames at");
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw_bad_input("curve_frames: the curve's length must be a positive number");
  }
  const double up_length = glm::length(options.up);
  if (!(up_length > 0.0) || !std::isfinite(up_length)) {
    throw_bad_input("curve_frames: the up vector must be finite and non-zero");
  }
  if (!(options.zero_curvature >= 0.0) || !std::isfinite(options.zero_curvature)) {
    throw_bad_input("curve_frames: zero_curvature must be a non-negative number");
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FrameParameter& p = samples[i];
    if (p.segment >= pieces.size() || !(p.u >= 0.0 && p.u <= 1.0) || !std::isfinite(p.s)) {
      throw_bad_input("curve_frames: sample " + std::to_string(i) + " (segment " +
                      std::to_string(p.segment) + ", u " + std::to_string(p.u) +
                      ") is not on the curve of " + std::to_string(pieces.size()) +
                      " pieces (u in [0, 1], s finite)");
    }
  }

  CurveFrames out;
  out.samples.resize(samples.size());
  std::vector<Vec3> frenet_normal(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const PieceDerivatives d = piece_derivatives(pieces[samples[i].segment], samples[i].u);
    FrameSample& f = out.samples[i];
    f.s = samples[i].s;
    f.position = d.d[0];
    f.tangent = unit_tangent(d);
    const CurvatureTorsion k = curvature_torsion(d.d[1], d.d[2], d.d[3]);
    f.curvature = k.curvature;
    f.torsion = k.torsion;
    f.frenet = frenet_defined(d.d[1], d.d[2], length, options.zero_curvature);
    // Where C' x C'' is (nearly) zero, the torsion is rounding over rounding: report 0.
    if (!f.frenet) f.torsion = 0.0;
    if (f.frenet) frenet_normal[i] = perpendicular_unit(d.d[2], f.tangent);
  }

  const bool frenet = options.method == CurveFrameMethod::Frenet;
  auto point = [&](std::size_t i) {
    return Point{out.samples[i].position, out.samples[i].tangent};
  };
  Vec3 r = first_normal(out.samples[0].tangent, options.up / up_length, &out.used_fallback_up);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) r = double_reflection_step(point(i - 1), point(i), r);
    // Frenet: a defined Frenet frame resets the carried normal; elsewhere the RMF carries on.
    if (frenet && out.samples[i].frenet) r = frenet_normal[i];
    out.samples[i].normal = r;
  }

  if (closed && !frenet && options.distribute_holonomy) {
    const PieceDerivatives d = piece_derivatives(pieces[0], 0.0);
    const Point start{d.d[0], unit_tangent(d)};
    const Vec3 end = double_reflection_step(point(samples.size() - 1), start, r);
    const Vec3 t0 = out.samples[0].tangent;
    out.holonomy = signed_angle(out.samples[0].normal, perpendicular_unit(end, t0), t0);
    for (FrameSample& f : out.samples) {
      f.normal = rotated_about(f.normal, f.tangent, -out.holonomy * (f.s / length));
    }
  }
  for (FrameSample& f : out.samples) f.binormal = glm::cross(f.tangent, f.normal);
  return out;
}

}  // namespace vks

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
#include <string>
#include <vector>

#include "gpu_fixture.hpp"
#include "pieces_bound.hpp"
#include "vkspline/core/catmull_rom_param.hpp"
#include "vkspline/core/curve_frames.hpp"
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

// The first-order bound on the angle between the GPU's and the CPU's RMF normal at every
// sample (docs/FRAMES.md, "The GPU's error"), from the pieces' bound on C and C'.
std::vector<double> rmf_bound(const FrameCase& c, std::span<const FrameParameter> samples,
                              const CurveFrames& cpu, const Vec3& up, std::uint64_t levels) {
  const std::size_t n = samples.size();
  std::vector<double> dx(n + 1), dt(n + 1);
  std::vector<Vec3> x(n + 1), t(n + 1);
  auto fill = [&](std::size_t i, std::uint32_t k, double u) {
    const PiecesBound::Sample b = c.bound->at_parameter(k, static_cast<float>(u));
    x[i] = b.position;
    t[i] = glm::normalize(b.derivative);
    dx[i] = glm::length(b.position_bound);
    // |v/|v| - v'/|v'|| <= 2 |v - v'| / |v|, plus the float normalization's own rounding.
    dt[i] = 2.0 * glm::length(b.derivative_bound) / glm::length(b.derivative) + 4.0 * kU;
  };
  for (std::size_t i = 0; i < n; ++i) fill(i, samples[i].segment, samples[i].u);
  const bool wrap = c.closed;
  if (wrap) fill(n, 0, 0.0);
  // Per step: a = unit(x_i - x_i-1), b = unit(t_i - H_a t_i-1); q = (a x b, a . b); the
  // rotation's error 2 |dq| <= 2 sqrt(2) (|da| + |db|), plus q's own rounding (2 gamma_3 on
  // each of a . b and a x b, and the renormalization: 16u of angle).
  const std::size_t steps = wrap ? n + 1 : n;
  std::vector<double> step(steps, 0.0);
  for (std::size_t i = 1; i < steps; ++i) {
    const double l1 = glm::length(x[i] - x[i - 1]);
    const Vec3 a = l1 > 0.0 ? (x[i] - x[i - 1]) / l1 : t[i - 1];
    const double da = l1 > 0.0 ? 2.0 * (dx[i] + dx[i - 1]) / l1 + 4.0 * kU : dt[i - 1];
    const Vec3 tl = t[i - 1] - 2.0 * glm::dot(a, t[i - 1]) * a;
    const double dtl = dt[i - 1] + 2.0 * da + 6.0 * kU;
    const double l2 = glm::length(t[i] - tl);
    const double db = 2.0 * (dt[i] + dtl) / l2 + 4.0 * kU;
    step[i] = 2.0 * std::sqrt(2.0) * (da + db) + 16.0 * kU;
  }
  // The scan: each composition (a quaternion product, 4-term sums: gamma_4 of |q1||q2| a
  // component, then the division by the norm) adds at most 24u of angle; a prefix is a tree
  // of i compositions plus at most kItems + log2(64) + 1 with the identity a level.
  const double per_combine = 24.0 * kU;
  const double depth = static_cast<double>(levels) * (VKS_FRAMES_SCAN_ITEMS + 6 + 1);
  // The first normal: up made perpendicular to t0, moved by dt0 / sin(angle(up, t0)).
  const double sin0 = glm::length(glm::cross(up, t[0]));
  const double dn0 = dt[0] / std::max(sin0, 1e-3) + 8.0 * kU;
  std::vector<double> out(n);
  double carried = dn0;
  for (std::size_t i = 0; i < n; ++i) {
    carried += step[i];
    out[i] = carried + (static_cast<double>(i) + depth) * per_combine + dt[i] + 16.0 * kU;
  }
  if (wrap) {
    // The holonomy is the angle of the end's normal: its error is the carried error at the
    // end; s / length of it goes to sample i (the cos/sin of the float angle add 8u |h|).
    const double end = carried + step[n] + (static_cast<double>(n) + depth) * per_combine + dt[0] +
                       dn0 + 8.0 * kU * std::abs(cpu.holonomy);
    const double length = cpu.samples.back().s;  // only its ratio matters; see below
    (void)length;
    for (std::size_t i = 0; i < n; ++i) out[i] += end;
  }
  return out;
}

struct Report {
  double worst_units = 0.0;
  double worst_angle = 0.0;
  std::string worst_case;
  std::size_t samples = 0;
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
  std::uint64_t levels = 1;
  for (std::uint64_t k = samples.size() + 1; k > VKS_FRAMES_SCAN_BLOCK;
       k = (k + VKS_FRAMES_SCAN_BLOCK - 1) / VKS_FRAMES_SCAN_BLOCK) {
    ++levels;
  }
  const std::vector<double> bound = rmf_bound(c, samples, cpu, options.up, levels);
  double worst = 0.0, worst_angle = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double angle = angle_between(vec(gpu[i].normal), cpu.samples[i].normal);
    EXPECT_LE(angle, bound[i]) << c.name << " sample " << i;
    EXPECT_NEAR(
        glm::length(vec(gpu[i].binormal) - glm::cross(vec(gpu[i].tangent), vec(gpu[i].normal))),
        0.0, 1e-5);
    worst = std::max(worst, angle / bound[i]);
    worst_angle = std::max(worst_angle, angle);
  }
  std::printf(
      "%-32s %6zu samples: worst angle %.3g rad, %.4f of the bound (bound at the end %.3g)\n",
      c.name.c_str(), samples.size(), worst_angle, worst, bound.back());
  report.samples += samples.size();
  if (worst > report.worst_units) {
    report.worst_units = worst;
    report.worst_case = c.name;
  }
  report.worst_angle = std::max(report.worst_angle, worst_angle);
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
      "RMF, GPU against CPU: %zu samples, worst angle %.3g rad, worst %.4f of the bound "
      "(%s)\n",
      report.samples, report.worst_angle, report.worst_units, report.worst_case.c_str());
  EXPECT_GT(report.samples, 1000u);
}

TEST_F(FramesTest, multi_level_scan_matches_the_cpu) {
  // Enough samples for three scan levels (> 256^2), on a helix-like closed NURBS-free loop.
  std::vector<Vec3> points;
  for (int i = 0; i < 40; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 40;
    points.emplace_back(20.0 * std::cos(a), 12.0 * std::sin(a), 4.0 * std::sin(3.0 * a));
  }
  Curve curve;
  curve.name = "loop";
  curve.points = points;
  curve.kind = UniformCubic{};
  gpu::Framer framer(context());
  Report report;
  auto c = case_of(context(), curve, true, "multi-level loop");
  ASSERT_TRUE(c);
  check_rmf(framer, *c, 1700, report);  // 68000 samples
}

}  // namespace
}  // namespace vks::gpu_test

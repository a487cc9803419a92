// Pieces on the GPU (gpu::ResidentPieces): NURBS of degree 1..7 with clamped, unclamped,
// non-uniform and periodic knots and weights from 1 to 1e-3..1e3, and Catmull-Rom with
// centripetal and chordal parameterization. Every GPU piece point and every GPU sample
// against its own derived float32 bound (pieces_bound.hpp) around the double reference
// (vks::bezier_pieces / vks::catmull_rom_segment, vks::rational_de_casteljau); the upload-once
// rule; the NURBS circle; the subdivision modes against vks::subdivide_pieces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/catmull_rom_param.hpp"
#include "core/error.hpp"
#include "core/nurbs.hpp"
#include "core/rational_subdivision.hpp"
#include "core/track.hpp"
#include "expect_error.hpp"
#include "gpu/resident_curve.hpp"
#include "gpu/resident_pieces.hpp"
#include "gpu/subdivider.hpp"
#include "gpu_fixture.hpp"
#include "pieces_bound.hpp"

namespace vks::gpu_test {
namespace {

enum class Knots { Clamped, Unclamped, NonUniform, Periodic };
enum class Weights { One, Mild, Extreme };

const char* knots_name(Knots k) {
  switch (k) {
    case Knots::Clamped:
      return "clamped";
    case Knots::Unclamped:
      return "unclamped";
    case Knots::NonUniform:
      return "non-uniform";
    case Knots::Periodic:
      return "periodic";
  }
  return "?";
}
const char* weights_name(Weights w) {
  switch (w) {
    case Weights::One:
      return "1";
    case Weights::Mild:
      return "0.5..2";
    case Weights::Extreme:
      return "1e-3..1e3";
  }
  return "?";
}

// Random float32 values (exact in both precisions, so input rounding is not the question).
double random_float(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return static_cast<double>(static_cast<float>(d(rng)));
}

struct Case {
  NurbsCurve curve;
  bool closed;
  std::string label;
};

Case make_case(int degree, Knots kind, Weights weights, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> points(n);
  const double offset = random_float(rng, -100.0, 100.0);
  for (Vec3& p : points) {
    p = Vec3(offset + random_float(rng, -10.0, 10.0), random_float(rng, -10.0, 10.0),
             random_float(rng, -10.0, 10.0));
  }
  std::vector<double> w(n, 1.0);
  if (weights == Weights::Mild) {
    for (double& x : w) x = random_float(rng, 0.5, 2.0);
  } else if (weights == Weights::Extreme) {
    for (double& x : w) x = std::pow(10.0, random_float(rng, -3.0, 3.0));
  }
  std::ostringstream label;
  label << "degree " << degree << ", " << knots_name(kind) << " knots, weights "
        << weights_name(weights) << ", seed " << seed;
  switch (kind) {
    case Knots::Clamped:
      return {NurbsCurve(degree, points, w, clamped_knots(degree, n)), false, label.str()};
    case Knots::Unclamped:
      return {NurbsCurve(degree, points, w, uniform_knots(degree, n)), false, label.str()};
    case Knots::NonUniform: {
      // Clamped at 1000 (the two-float knots' case), random spacing, some interior knots of
      // multiplicity up to p.
      std::vector<double> t(static_cast<std::size_t>(degree) + 1, 1000.0);
      while (t.size() < n) {
        const double next = t.back() + random_float(rng, 0.01, 3.0);
        const std::size_t copies = 1 + rng() % static_cast<std::uint64_t>(degree);
        for (std::size_t c = 0; c < copies && t.size() < n; ++c) t.push_back(next);
      }
      const double end = t.back() + random_float(rng, 0.01, 3.0);
      while (t.size() < n + static_cast<std::size_t>(degree) + 1) t.push_back(end);
      return {NurbsCurve(degree, points, w, t), false, label.str()};
    }
    case Knots::Periodic:
      return {make_periodic_nurbs(degree, points, w), true, label.str()};
  }
  throw std::logic_error("unknown knot kind");
}

struct Worst {
  double piece_units = 0.0;        // |Q^ - Q| / E
  double position_units = 0.0;     // |C^ - C| / bound
  double derivative_units = 0.0;   // |C'^ - C'| / bound
  double position_relative = 0.0;  // |C^ - C| / max |C|
  std::uint64_t samples = 0;
  std::uint64_t violations = 0;
  std::string first_violation;

  void merge(const Worst& o) {
    piece_units = std::max(piece_units, o.piece_units);
    position_units = std::max(position_units, o.position_units);
    derivative_units = std::max(derivative_units, o.derivative_units);
    position_relative = std::max(position_relative, o.position_relative);
    samples += o.samples;
    violations += o.violations;
    if (first_violation.empty()) first_violation = o.first_violation;
  }
};

void note(Worst& worst, double error, double bound, double& slot, const std::string& what) {
  const double units = bound > 0.0 ? error / bound : (error > 0.0 ? INFINITY : 0.0);
  slot = std::max(slot, units);
  if (!(error <= bound)) {
    ++worst.violations;
    if (worst.first_violation.empty()) {
      std::ostringstream s;
      s << what << ": error " << error << " > bound " << bound;
      worst.first_violation = s.str();
    }
  }
}

// The GPU pieces and the samples of `resident` against `bound`.
Worst check(gpu::Evaluator& evaluator, const gpu::ResidentPieces& resident,
            const PiecesBound& bound, std::uint32_t n, const std::string& label) {
  Worst worst;
  const std::vector<glm::vec4> pieces = resident.read_pieces();
  EXPECT_EQ(resident.piece_count(), bound.piece_count()) << label;
  if (resident.piece_count() != bound.piece_count()) return worst;
  for (std::size_t k = 0; k < bound.piece_count(); ++k) {
    const std::vector<Vec4> gpu = gpu_piece(pieces, bound.degree(), k);
    for (std::size_t j = 0; j < gpu.size(); ++j) {
      for (int c = 0; c < 4; ++c) {
        note(worst, std::abs(gpu[j][c] - bound.piece(k)[j][c]), bound.piece_error(k)[c],
             worst.piece_units,
             label + ", piece " + std::to_string(k) + " point " + std::to_string(j));
      }
    }
  }
  const std::vector<gpu::GpuSample> rows = gpu::sample_all(evaluator, resident, n);
  const std::uint64_t expected = bound.piece_count() * n + (resident.closed() ? 0 : 1);
  EXPECT_EQ(rows.size(), expected) << label;
  if (rows.size() != expected) return worst;
  for (std::uint64_t row = 0; row < rows.size(); ++row) {
    const std::size_t k = std::min<std::size_t>(row / n, bound.piece_count() - 1);
    const auto j = static_cast<std::uint32_t>(row - k * n);
    const PiecesBound::Sample s = bound.at(k, j, n);
    const double scale =
        std::max({std::abs(s.position.x), std::abs(s.position.y), std::abs(s.position.z)});
    for (int c = 0; c < 3; ++c) {
      const double ep = std::abs(rows[row].position[c] - s.position[c]);
      const double ed = std::abs(rows[row].derivative[c] - s.derivative[c]);
      const std::string where =
          label + ", piece " + std::to_string(k) + " sample " + std::to_string(j);
      note(worst, ep, s.position_bound[c], worst.position_units, where + " position");
      note(worst, ed, s.derivative_bound[c], worst.derivative_units, where + " derivative");
      if (scale > 0.0) worst.position_relative = std::max(worst.position_relative, ep / scale);
    }
    ++worst.samples;
  }
  return worst;
}

class PiecesTest : public GpuTest {};

TEST_F(PiecesTest, nurbs_pieces_and_samples_within_the_derived_bound) {
  std::map<int, Worst> by_degree;
  std::map<std::string, Worst> by_weights;
  std::uint64_t seed = 1;
  for (int degree : {1, 2, 3, 4, 5, 7}) {
    for (Knots kind : {Knots::Clamped, Knots::Unclamped, Knots::NonUniform, Knots::Periodic}) {
      for (Weights weights : {Weights::One, Weights::Mild, Weights::Extreme}) {
        for (int repeat = 0; repeat < 2; ++repeat) {
          const Case c =
              make_case(degree, kind, weights, 12 + static_cast<std::size_t>(degree), seed++);
          const gpu::ResidentPieces resident =
              gpu::ResidentPieces::nurbs(context(), c.curve, c.closed);
          const PiecesBound bound = PiecesBound::nurbs(c.curve);
          const Worst w = check(evaluator(), resident, bound, 33, c.label);
          by_degree[degree].merge(w);
          by_weights[weights_name(weights)].merge(w);
        }
      }
    }
  }
  std::printf(
      "NURBS on the GPU, worst error in units of its derived bound (and relative to |C|):\n");
  for (const auto& [degree, w] : by_degree) {
    std::printf("  degree %d: pieces %.3f, positions %.3f (%.2e), derivatives %.3f, %llu samples\n",
                degree, w.piece_units, w.position_units, w.position_relative, w.derivative_units,
                static_cast<unsigned long long>(w.samples));
    EXPECT_EQ(w.violations, 0u) << "degree " << degree << ": " << w.first_violation;
    EXPECT_GT(w.samples, 0u);
  }
  for (const auto& [name, w] : by_weights) {
    std::printf("  weights %s: positions %.3f (%.2e), derivatives %.3f\n", name.c_str(),
                w.position_units, w.position_relative, w.derivative_units);
  }
}

TEST_F(PiecesTest, nurbs_uploads_once) {
  const Case c = make_case(3, Knots::NonUniform, Weights::Mild, 40, 99);
  const std::uint64_t before = context().bytes_uploaded();
  const gpu::ResidentPieces resident = gpu::ResidentPieces::nurbs(context(), c.curve, false);
  const std::uint64_t uploaded = context().bytes_uploaded() - before;
  const std::size_t n = c.curve.point_count();
  const std::size_t knots = c.curve.knots().size();
  EXPECT_EQ(uploaded, resident.uploaded_bytes());
  EXPECT_EQ(uploaded, 16 * n + 8 * knots + 4 * c.curve.span_count());

  gpu::Subdivider subdivider(context());  // (its constructor uploads the natural pivot tables)
  const std::uint64_t after_upload = context().bytes_uploaded();
  for (std::uint32_t samples : {4u, 64u, 1000u}) {
    const auto rows = gpu::sample_all(evaluator(), resident, samples);
    EXPECT_EQ(rows.size(), resident.piece_count() * samples + 1);
  }
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Flatness;
  options.tolerance = 0.01;
  EXPECT_GT(gpu::subdivide_all(subdivider, resident, options).size(), resident.piece_count());
  EXPECT_EQ(context().bytes_uploaded(), after_upload) << "evaluations must not upload";
}

TEST_F(PiecesTest, nurbs_circle_samples_lie_on_the_circle) {
  for (const char* name : {"nurbs_circle.json", "nurbs_circle_7.json"}) {
    const Track track = load_track(std::string(VKS_SOURCE_DIR) + "/tracks/" + name);
    ASSERT_EQ(track.curves.size(), 1u);
    const Curve& curve = track.curves[0];
    ASSERT_NE(curve.as<NurbsParams>(), nullptr) << name;
    const NurbsCurve nurbs = make_nurbs(curve);
    const gpu::ResidentPieces resident =
        gpu::ResidentPieces::nurbs(context(), nurbs, curve.closed());
    const PiecesBound bound = PiecesBound::nurbs(nurbs);
    const Worst w = check(evaluator(), resident, bound, 1000, name);
    EXPECT_EQ(w.violations, 0u) << w.first_violation;
    // On the circle: | |C^| - 1 | within the norm of the sample's bound (|C| = 1 exactly).
    const auto rows = gpu::sample_all(evaluator(), resident, 1000);
    double worst_radius = 0.0;
    double worst_bound_units = 0.0;
    Vec3 center(0.0);
    for (const Vec3& p : nurbs.points()) center += p;
    center /= static_cast<double>(nurbs.point_count());
    for (std::uint64_t row = 0; row < rows.size(); ++row) {
      const std::size_t k = std::min<std::size_t>(row / 1000, bound.piece_count() - 1);
      const auto j = static_cast<std::uint32_t>(row - k * 1000);
      const Vec3 p(rows[row].position[0], rows[row].position[1], rows[row].position[2]);
      const PiecesBound::Sample s = bound.at(k, j, 1000);
      const double radius_error =
          std::abs(glm::length(p - center) - glm::length(s.position - center));
      worst_radius = std::max(worst_radius, radius_error);
      worst_bound_units = std::max(worst_bound_units, radius_error / glm::length(s.position_bound));
    }
    std::printf(
        "%s on the GPU: worst | |C| - 1 | = %.3g (%.2f float ulps of 1; %.3f of the bound)\n", name,
        worst_radius, worst_radius / 0x1p-23, worst_bound_units);
    EXPECT_LE(worst_bound_units, 1.0);
    EXPECT_LT(worst_radius, 8 * 0x1p-23) << "float32 accuracy on the unit circle";
  }
}

TEST_F(PiecesTest, catmull_rom_alpha_within_the_derived_bound) {
  Worst all;
  std::map<double, Worst> by_alpha;
  std::uint64_t seed = 500;
  for (double alpha : {0.25, kCentripetalAlpha, kChordalAlpha}) {
    for (bool closed : {false, true}) {
      for (int shape = 0; shape < 3; ++shape) {
        std::mt19937_64 rng(seed++);
        std::vector<Vec3> points;
        // 0: random, 1: very uneven spacing (clusters and long jumps), 2: repeated points
        for (int i = 0; i < 24; ++i) {
          Vec3 p(random_float(rng, -10, 10), random_float(rng, -10, 10),
                 random_float(rng, -10, 10));
          if (shape % 3 == 1 && i % 3 != 0 && !points.empty()) {
            p = points.back() +
                Vec3(random_float(rng, -1e-3, 1e-3), random_float(rng, -1e-3, 1e-3), 0.0);
            p = Vec3(glm::vec3(p));
          }
          if (shape % 3 == 2 && i % 4 == 1 && !points.empty()) p = points.back();
          points.push_back(p);
        }
        const gpu::ResidentCurve curve(context(), points);
        const std::uint64_t before = context().bytes_uploaded();
        const gpu::ResidentPieces resident = gpu::ResidentPieces::catmull_rom(curve, alpha, closed);
        EXPECT_EQ(context().bytes_uploaded(), before) << "the points are resident";
        const PiecesBound bound = PiecesBound::catmull_rom(points, alpha, closed);
        std::ostringstream label;
        label << "catmull-rom alpha " << alpha << (closed ? ", closed" : ", open") << ", shape "
              << shape;
        const Worst w = check(evaluator(), resident, bound, 29, label.str());
        by_alpha[alpha].merge(w);
        all.merge(w);
      }
    }
  }
  for (const auto& [alpha, w] : by_alpha) {
    std::printf(
        "catmull-rom alpha %.2f on the GPU: pieces %.3f, positions %.3f (%.2e), derivatives %.3f "
        "of the bound\n",
        alpha, w.piece_units, w.position_units, w.position_relative, w.derivative_units);
  }
  EXPECT_EQ(all.violations, 0u) << all.first_violation;
  EXPECT_GT(all.samples, 0u);
}

// Distance from x to the segment [a, b].
double distance_to_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(x - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(x - (a + t * ab));
}

Vec3 pixels(const ScreenSpace& screen, const Vec3& x) {
  const glm::dvec4 c = screen.view_projection * glm::dvec4(x, 1.0);
  return {(c.x / c.w + 1.0) * 0.5 * screen.viewport_width,
          (c.y / c.w + 1.0) * 0.5 * screen.viewport_height, 0.0};
}

// The CPU's measures that decide a piece's count (each count is a ceiling): the whole piece's
// and, in the flatness modes of a rational curve, its sub-pieces'. To tell a float-ambiguous
// count: one of them within 1e-5 (relative) of an integer.
bool ambiguous_count(std::span<const Vec4> q, const SubdivisionOptions& options, bool rational) {
  auto near_integer = [](double x) {
    return std::round(x) >= 1.0 && std::abs(x - std::round(x)) <= 1e-5 * x;
  };
  if (options.mode == SubdivisionMode::MaxLength) {
    return near_integer(speed_bound_integral(rational_speed_bounds(q), 1.0) / options.length);
  }
  auto measure = [&](std::span<const Vec4> points) {
    if (options.mode == SubdivisionMode::ScreenFlatness) {
      const ScreenBound b = rational_screen_bound(points, options.screen, rational);
      if (b.in_front) return std::sqrt(b.second_derivative / (8.0 * options.tolerance));
    }
    const double t = options.mode == SubdivisionMode::ScreenFlatness
                         ? options.screen.fallback_tolerance
                         : options.tolerance;
    return std::sqrt(rational_bound(points).r2 / (8.0 * t));
  };
  if (near_integer(measure(q))) return true;
  if (!rational) return false;
  for (const std::vector<Vec4>& sub : rational_sub_pieces(q)) {
    if (near_integer(measure(sub))) return true;
  }
  return false;
}

TEST_F(PiecesTest, subdivision_matches_the_cpu_reference_and_keeps_its_guarantees) {
  gpu::Subdivider subdivider(context());
  struct Stats {
    double worst_ratio = 0.0;  // chord / L, deviation / T (object or pixels)
    double worst_position_units = 0.0;
    std::size_t pieces = 0, ambiguous = 0, differ_from_exact = 0, vertices = 0, over_budget = 0;
    std::size_t cpu_vertices = 0;
  };
  std::map<std::string, Stats> stats;
  std::uint64_t seed = 900;
  for (int degree : {2, 3, 5}) {
    for (Knots kind : {Knots::Clamped, Knots::NonUniform, Knots::Periodic}) {
      for (Weights weights : {Weights::One, Weights::Mild, Weights::Extreme}) {
        const Case c =
            make_case(degree, kind, weights, 10 + static_cast<std::size_t>(degree), seed++);
        const gpu::ResidentPieces resident =
            gpu::ResidentPieces::nurbs(context(), c.curve, c.closed);
        const std::vector<BezierPiece> exact = bezier_pieces(c.curve);
        const std::vector<glm::vec4> gpu_points = resident.read_pieces();
        const PiecesBound bound = PiecesBound::nurbs(c.curve);
        Vec3 center(0.0);
        for (const Vec3& p : c.curve.points()) center += p;
        center /= static_cast<double>(c.curve.point_count());

        for (SubdivisionMode mode : {SubdivisionMode::MaxLength, SubdivisionMode::Flatness,
                                     SubdivisionMode::ScreenFlatness}) {
          SubdivisionOptions options;
          options.mode = mode;
          options.length = 0.5;
          options.tolerance = mode == SubdivisionMode::ScreenFlatness ? 0.5 : 0.01;
          options.screen.viewport_width = 1280;
          options.screen.viewport_height = 720;
          options.screen.min_w = 0.1;
          options.screen.fallback_tolerance = 0.01;
          options.screen.view_projection =
              glm::perspective(glm::radians(60.0), 1280.0 / 720.0, 0.1, 1000.0) *
              glm::lookAt(center + Vec3(0.0, -40.0, 15.0), center, Vec3(0.0, 0.0, 1.0));
          const char* mode_name = mode == SubdivisionMode::MaxLength  ? "max-length"
                                  : mode == SubdivisionMode::Flatness ? "flatness"
                                                                      : "screen";
          const std::string label = c.label + ", " + mode_name;
          Stats& st = stats[std::string(mode_name) + ", weights " + weights_name(weights)];

          // Extreme weights make the bound loose (far more lines than the curve needs): such a
          // case runs only within a budget, and the cases over it are counted.
          options.max_vertices = 400000;
          Subdivision cpu;
          try {
            cpu = subdivide_pieces(exact, c.closed, options);
          } catch (const vks::Error& error) {
            if (error.code() != vks::ErrorCode::LimitExceeded) throw;
            ++st.over_budget;
            EXPECT_EQ(weights, Weights::Extreme) << label << ": over the vertex budget";
            continue;
          }
          gpu::GpuSubdivisionSummary summary;
          const std::vector<gpu::GpuVertex> vertices =
              gpu::subdivide_all(subdivider, resident, options, &summary);
          ASSERT_EQ(vertices.size(), summary.vertex_count) << label;
          // Per-piece counts of the GPU output.
          std::vector<std::uint32_t> counts(exact.size(), 0);
          for (std::size_t v = 0; v + (c.closed ? 0 : 1) < vertices.size(); ++v)
            ++counts.at(vertices[v].segment);
          if (!c.closed) {
            EXPECT_EQ(vertices.back().segment, exact.size() - 1) << label;
            EXPECT_EQ(vertices.back().u, 1.0f) << label;
          }
          // Counts: the CPU reference's on the exact pieces. The GPU computes the measure in
          // float from its float pieces; where the measure lies within 1e-5 (relative) of an
          // integer the count may differ by one (ambiguous, counted). With weights spanning
          // 1e-3..1e3 the float measure itself cancels (w P - q0 w with w up to 1e3), so there
          // only the guarantees below are asserted and the differing counts are reported.
          for (std::size_t k = 0; k < exact.size(); ++k) {
            const bool ambiguous = ambiguous_count(exact[k].points, options, c.curve.rational());
            ++st.pieces;
            if (counts[k] != cpu.counts[k]) ++st.differ_from_exact;
            if (weights == Weights::Extreme) continue;
            if (ambiguous) {
              ++st.ambiguous;
              EXPECT_LE(std::max(counts[k], cpu.counts[k]) - std::min(counts[k], cpu.counts[k]), 1u)
                  << label;
            } else {
              EXPECT_EQ(counts[k], cpu.counts[k]) << label << ", piece " << k;
            }
          }
          st.cpu_vertices += cpu.vertices.size();
          st.vertices += vertices.size();
          // Guarantees, on the exact curve at the GPU's parameters, and the GPU positions
          // within the evaluation bound.
          auto exact_at = [&](const gpu::GpuVertex& v) {
            return rational_de_casteljau(exact[v.segment].points, v.u).position;
          };
          for (std::size_t v = 0; v < vertices.size(); ++v) {
            const PiecesBound::Sample s = bound.at_parameter(vertices[v].segment, vertices[v].u);
            for (int i = 0; i < 3; ++i) {
              const double e = std::abs(vertices[v].position[i] - s.position[i]);
              st.worst_position_units = std::max(st.worst_position_units, e / s.position_bound[i]);
              EXPECT_LE(e, s.position_bound[i]) << label << ", vertex " << v;
            }
          }
          for (std::size_t v = 0; v + 1 < vertices.size(); ++v) {
            const gpu::GpuVertex& a = vertices[v];
            const gpu::GpuVertex& b = vertices[v + 1];
            if (a.segment != b.segment && !(b.segment == a.segment + 1 && b.u == 0.0f)) continue;
            const Vec3 pa = exact_at(a);
            const Vec3 pb = exact_at(b);
            const auto& piece = exact[a.segment].points;
            const double ub = b.segment == a.segment ? b.u : 1.0;
            double ratio = 0.0;
            if (mode == SubdivisionMode::MaxLength) {
              ratio = glm::length(pb - pa) / options.length;
            } else {
              bool in_front =
                  mode == SubdivisionMode::ScreenFlatness &&
                  rational_screen_bound(gpu_piece(gpu_points, c.curve.degree(), a.segment),
                                        options.screen, c.curve.rational())
                      .in_front;
              for (int i = 1; i < 16; ++i) {
                const double u = a.u + (ub - a.u) * i / 16.0;
                const Vec3 x = rational_de_casteljau(piece, u).position;
                const double d = in_front ? distance_to_segment(pixels(options.screen, x),
                                                                pixels(options.screen, pa),
                                                                pixels(options.screen, pb))
                                          : distance_to_segment(x, pa, pb);
                const double t = in_front ? options.tolerance
                                 : mode == SubdivisionMode::ScreenFlatness
                                     ? options.screen.fallback_tolerance
                                     : options.tolerance;
                ratio = std::max(ratio, d / t);
              }
            }
            st.worst_ratio = std::max(st.worst_ratio, ratio);
            EXPECT_LE(ratio, 1.0 + 1e-4) << label << ", vertex " << v;
          }
        }
      }
    }
  }
  std::printf(
      "GPU subdivision of NURBS pieces (worst chord / L or deviation / T on the exact curve):\n");
  for (const auto& [name, st] : stats) {
    std::printf(
        "  %-30s worst %.4f, positions %.3f of the bound, %zu vertices (CPU %zu), %zu pieces: "
        "%zu ambiguous, %zu differ from the CPU's count, %zu cases over the budget\n",
        name.c_str(), st.worst_ratio, st.worst_position_units, st.vertices, st.cpu_vertices,
        st.pieces, st.ambiguous, st.differ_from_exact, st.over_budget);
    EXPECT_GT(st.vertices, 0u) << name << ": no case ran";
    EXPECT_LE(st.ambiguous * 20, st.pieces) << name << ": more than 5% of the counts ambiguous";
  }
}

TEST_F(PiecesTest, bad_input_is_refused_with_a_clear_error) {
  const Case c = make_case(3, Knots::Clamped, Weights::One, 8, 7);
  const gpu::ResidentCurve curve(context(), c.curve.points());
  EXPECT_THROW(gpu::ResidentPieces::catmull_rom(curve, 0.0, false), SplineError);
  EXPECT_THROW(gpu::ResidentPieces::catmull_rom(curve, 1.5, false), SplineError);
  const std::vector<Vec3> three(c.curve.points().begin(), c.curve.points().begin() + 3);
  const gpu::ResidentCurve short_curve(context(), three);
  EXPECT_THROW(gpu::ResidentPieces::catmull_rom(short_curve, 0.5, false), SplineError);
  // Weights whose products leave float32.
  std::vector<double> w(c.curve.point_count(), 1.0);
  w[2] = 1e-300;
  const NurbsCurve tiny(3, std::vector<Vec3>(c.curve.points().begin(), c.curve.points().end()), w,
                        clamped_knots(3, c.curve.point_count()));
  EXPECT_THROW(gpu::ResidentPieces::nurbs(context(), tiny, false), SplineError);
  const gpu::ResidentPieces resident = gpu::ResidentPieces::nurbs(context(), c.curve, false);
  EXPECT_ERROR(gpu::sample_all(evaluator(), resident, 0), vks::ErrorCode::BadInput);
  gpu::Subdivider subdivider(context());
  SubdivisionOptions recursive;
  recursive.mode = SubdivisionMode::Recursive;
  EXPECT_ERROR(gpu::subdivide_all(subdivider, resident, recursive), vks::ErrorCode::BadInput);
}

}  // namespace
}  // namespace vks::gpu_test

// The tessellation-shader path (gpu::Tessellator) against the double reference: every vertex
// the tessellator produced (capture mode) within the float32 bound of error_bound.hpp at the
// u it used; the chord guarantees of each mode measured with the reference; neighbouring
// segments meeting bit for bit; levels past the device's maximum; tubes on their cross-
// section; every course track. Validation (with synchronization validation) is on through
// the fixture: any message fails the test.
#include "gpu/tessellator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/reference.hpp"
#include "core/subdivision.hpp"
#include "core/track.hpp"
#include "error_bound.hpp"
#include "expect_error.hpp"
#include "gpu/detail/timing.hpp"
#include "gpu/resident_curve.hpp"
#include "gpu/subdivider.hpp"
#include "gpu_fixture.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;

Vec3 vec_of(const float (&v)[3]) {
  return Vec3(v[0], v[1], v[2]);
}

bool same_bits(const float (&a)[3], const float (&b)[3]) {
  return std::memcmp(a, b, sizeof(a)) == 0;
}

std::string describe(const Vec3& v) {
  char text[128];
  std::snprintf(text, sizeof(text), "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return text;
}

// Distance from x to the segment [a, b].
double distance_to_chord(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(glm::dot(x - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::length(x - (a + t * ab));
}

double max_coordinate(const Vec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

std::vector<Vec3> random_points(std::size_t n, double extent, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i)
    points.push_back(extent * Vec3(unit(rng), unit(rng), unit(rng)));
  return points;
}

// The smallest count >= n that the basis accepts.
std::size_t valid_count(BasisType basis, std::size_t n, bool closed) {
  n = std::max(n, min_points(basis, closed));
  while (point_count_error(basis, n, closed)) ++n;
  return n;
}

// The CPU's measure of a segment (its count is max(1, ceil)): the quantity whose float
// rounding can move the GPU's count by one where it sits next to an integer.
double cpu_measure(const Segment& bezier, const SubdivisionOptions& options) {
  switch (options.mode) {
    case SubdivisionMode::MaxLength: {
      double total = 0.0;
      for (double s : speed_bounds(bezier)) total += s / kSpeedBoundPieces;
      return total / options.length;
    }
    case SubdivisionMode::Flatness:
    case SubdivisionMode::Recursive: {
      const double m = std::max(glm::length(bezier[2] - 2.0 * bezier[1] + bezier[0]),
                                glm::length(bezier[3] - 2.0 * bezier[2] + bezier[1]));
      return std::sqrt(0.75 * m / options.tolerance);
    }
    case SubdivisionMode::ScreenFlatness: {
      const ScreenBound bound = screen_bound(bezier, options.screen);
      if (!bound.in_front) {
        SubdivisionOptions fallback = options;
        fallback.mode = SubdivisionMode::Flatness;
        fallback.tolerance = options.screen.fallback_tolerance;
        return cpu_measure(bezier, fallback);
      }
      return std::sqrt(bound.second_derivative / (8.0 * options.tolerance));
    }
  }
  return 0.0;
}

// Pixels of x on the screen of `screen` (the offset of the viewport does not matter here).
glm::dvec2 to_pixels(const Vec3& x, const ScreenSpace& screen) {
  const glm::dvec4 clip = screen.view_projection * glm::dvec4(x, 1.0);
  return {0.5 * screen.viewport_width * clip.x / clip.w,
          0.5 * screen.viewport_height * clip.y / clip.w};
}

double distance_to_chord_2d(const glm::dvec2& x, const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(glm::dot(x - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::length(x - (a + t * ab));
}

// What checking one capture found.
struct Report {
  std::uint64_t vertices = 0;
  std::uint64_t violations = 0;  // vertices outside their bound, unwritten, misplaced
  std::string first_violation;
  double position_units = 0.0;  // worst error in units of its bound
  double derivative_units = 0.0;
  std::uint64_t count_differences = 0;   // segments whose count differs from the CPU's
  std::uint64_t unexplained_counts = 0;  // ... by more than float rounding can explain
  std::uint64_t cracks = 0;              // neighbours whose shared end differs in any bit
  double worst_chord_ratio = 0.0;        // MaxLength: chord / L
  double worst_deviation_ratio = 0.0;    // Flatness modes: distance from the chord / T
  std::uint32_t most_lines = 0;

  void violation(const std::string& text) {
    if (violations++ == 0) first_violation = text;
  }
  void merge(const Report& other) {
    vertices += other.vertices;
    if (violations == 0 && other.violations > 0) first_violation = other.first_violation;
    violations += other.violations;
    position_units = std::max(position_units, other.position_units);
    derivative_units = std::max(derivative_units, other.derivative_units);
    count_differences += other.count_differences;
    unexplained_counts += other.unexplained_counts;
    cracks += other.cracks;
    worst_chord_ratio = std::max(worst_chord_ratio, other.worst_chord_ratio);
    worst_deviation_ratio = std::max(worst_deviation_ratio, other.worst_deviation_ratio);
    most_lines = std::max(most_lines, other.most_lines);
  }
  std::string summary() const {
    char text[320];
    std::snprintf(text, sizeof(text),
                  "%llu vertices, worst position %.3g bound, derivative %.3g bound, chord/L %.6f, "
                  "deviation/T %.6f, %llu count(s) one off the CPU's, longest segment %u lines",
                  static_cast<unsigned long long>(vertices), position_units, derivative_units,
                  worst_chord_ratio, worst_deviation_ratio,
                  static_cast<unsigned long long>(count_differences), most_lines);
    return text;
  }
};

// Every check of a curve capture: completeness and order, the float32 bound at the captured
// u, the counts against the CPU's, bitwise shared ends, and the mode's chord guarantee
// measured densely with the reference.
Report check_capture(const Spline& spline, const gpu::CurveCapture& capture,
                     const SubdivisionOptions& options, const std::string& label) {
  const ReferenceEvaluator reference(spline);
  const ErrorBound bound(spline);
  const std::size_t segments = spline.segment_count();
  Report report;
  if (capture.counts.size() != segments || capture.first.size() != segments) {
    report.violation(label + ": the capture has " + std::to_string(capture.counts.size()) +
                     " segments, expected " + std::to_string(segments));
    return report;
  }
  constexpr int kDense = 16;  // reference samples inside each line for the deviation
  for (std::size_t k = 0; k < segments; ++k) {
    const std::uint32_t n = capture.counts[k];
    report.most_lines = std::max(report.most_lines, n);
    const Segment bezier = reference.bezier(k);
    const double x = cpu_measure(bezier, options);
    const auto cpu_count = static_cast<std::uint32_t>(std::max(1.0, std::ceil(x)));
    if (n != cpu_count) {
      ++report.count_differences;
      // Float rounding of a measure within a relative 1e-5 of an integer may land on either
      // side; anything else is a different bound.
      const double nearest = std::round(x);
      const bool ambiguous = std::abs(x - nearest) <= 1e-5 * std::max(1.0, x) &&
                             (n == cpu_count + 1 || n + 1 == cpu_count);
      if (!ambiguous) {
        ++report.unexplained_counts;
        report.violation(label + " segment " + std::to_string(k) + ": " + std::to_string(n) +
                         " lines, the CPU's bound gives " + std::to_string(cpu_count) +
                         " (measure " + std::to_string(x) + ")");
      }
    }
    if (k + 1 < segments && capture.first[k + 1] != capture.first[k] + n + 1) {
      report.violation(label + " segment " + std::to_string(k) + ": slots do not follow on");
    }
    double previous_u = -1.0;
    for (std::uint32_t i = 0; i <= n; ++i) {
      const gpu::TessVertex& v = capture.at(k, i);
      ++report.vertices;
      const std::string where = label + " segment " + std::to_string(k) + " vertex " +
                                std::to_string(i) + "/" + std::to_string(n);
      if (v.segment != k) {
        report.violation(where + ": slot holds segment " + std::to_string(v.segment) +
                         (v.segment == VKS_TESS_UNWRITTEN ? " (never written)" : "") +
                         (v.segment == VKS_TESS_MISMATCH ? " (counts disagreed)" : ""));
        continue;
      }
      const double u = v.u;
      if ((i == 0 && u != 0.0) || (i == n && u != 1.0) || !(u > previous_u)) {
        report.violation(where + ": u " + std::to_string(u) + " out of order or not exact");
      }
      previous_u = u;
      const CurvePoint want = reference.at(k, u);
      const SampleBound limit = bound.at(k, u);
      const Vec3 p = vec_of(v.position);
      const Vec3 d = vec_of(v.derivative);
      double units_p = 0.0, units_d = 0.0;
      for (int c = 0; c < 3; ++c) {
        units_p = std::max(units_p, std::abs(p[c] - want.position[c]) / limit.position[c]);
        units_d = std::max(units_d, std::abs(d[c] - want.d1[c]) / limit.derivative[c]);
      }
      report.position_units = std::max(report.position_units, units_p);
      report.derivative_units = std::max(report.derivative_units, units_d);
      if (!(units_p <= 1.0 && units_d <= 1.0)) {
        report.violation(where + " u " + std::to_string(u) + ": p " + describe(p) + " ref " +
                         describe(want.position) + " bound " + describe(limit.position) + "; d " +
                         describe(d) + " ref " + describe(want.d1));
      }
      if (i == n) continue;
      // The line from vertex i to i + 1, with the positions the GPU produced; their own
      // rounding (the bound at each end) is the slack of the guarantee.
      const gpu::TessVertex& w = capture.at(k, i + 1);
      if (w.segment != k) continue;  // reported at i + 1
      const Vec3 a = p, b = vec_of(w.position);
      const double slack = std::sqrt(3.0) * (max_coordinate(limit.position) +
                                             max_coordinate(bound.at(k, w.u).position));
      if (options.mode == SubdivisionMode::MaxLength) {
        const double chord = glm::length(b - a);
        report.worst_chord_ratio = std::max(report.worst_chord_ratio, chord / options.length);
        if (!(chord <= options.length * (1.0 + 1e-5) + slack)) {
          report.violation(where + ": chord " + std::to_string(chord) + " longer than L " +
                           std::to_string(options.length));
        }
        continue;
      }
      const bool on_screen = options.mode == SubdivisionMode::ScreenFlatness &&
                             screen_bound(bezier, options.screen).in_front;
      const double tolerance = options.mode == SubdivisionMode::ScreenFlatness && !on_screen
                                   ? options.screen.fallback_tolerance
                                   : options.tolerance;
      double deviation = 0.0;
      double pixel_slack = 0.0;
      for (int s = 1; s < kDense; ++s) {
        const double t = u + (static_cast<double>(w.u) - u) * s / kDense;
        const Vec3 q = reference.at(k, t).position;
        if (on_screen) {
          deviation = std::max(deviation, distance_to_chord_2d(to_pixels(q, options.screen),
                                                               to_pixels(a, options.screen),
                                                               to_pixels(b, options.screen)));
        } else {
          deviation = std::max(deviation, distance_to_chord(q, a, b));
        }
      }
      if (on_screen) {
        // The ends' rounding, in pixels: a float ulp of a coordinate moves a pixel by at most
        // the projection's scale times it; 1e-3 pixel is far above that here.
        pixel_slack = 1e-3;
      }
      report.worst_deviation_ratio = std::max(report.worst_deviation_ratio, deviation / tolerance);
      if (!(deviation <= tolerance * (1.0 + 1e-4) + (on_screen ? pixel_slack : slack))) {
        report.violation(where + ": the curve is " + std::to_string(deviation) +
                         (on_screen ? " pixels" : "") + " from the chord, tolerance " +
                         std::to_string(tolerance));
      }
    }
  }
  // Crack-free: u = 1 of segment k and u = 0 of the next are the same floats.
  const std::size_t joins = spline.spec().closed ? segments : segments - 1;
  for (std::size_t k = 0; k < joins; ++k) {
    const std::size_t next = (k + 1) % segments;
    const gpu::TessVertex& end = capture.at(k, capture.counts[k]);
    const gpu::TessVertex& start = capture.at(next, 0);
    if (!same_bits(end.position, start.position)) {
      ++report.cracks;
      report.violation(label + ": segment " + std::to_string(k) + " ends at " +
                       describe(vec_of(end.position)) + ", segment " + std::to_string(next) +
                       " starts at " + describe(vec_of(start.position)));
    }
  }
  return report;
}

// The fixture: one Tessellator for the binary, made after the device check, gone before the
// context.
class TessellatorTest : public GpuTest {
 protected:
  static void TearDownTestSuite() {
    tessellator_.reset();
    low_level_.reset();
  }
  static gpu::Tessellator& tessellator() {
    if (!tessellator_) tessellator_ = std::make_unique<gpu::Tessellator>(context());
    return *tessellator_;
  }
  // max_level 4: the several-lines and several-pieces paths with a handful of vertices.
  static gpu::Tessellator& low_level() {
    if (!low_level_) {
      gpu::TessellatorOptions options;
      options.max_level = 4;
      low_level_ = std::make_unique<gpu::Tessellator>(context(), options);
    }
    return *low_level_;
  }

  // Uploads, captures and checks; fails the test on any violation.
  Report capture_and_check(const std::vector<Vec3>& points, const CurveSpec& spec,
                           const SubdivisionOptions& options, const std::string& label,
                           gpu::Tessellator* with = nullptr) {
    const Spline spline(points, spec);
    const gpu::ResidentCurve curve(context(), points);
    const gpu::CurveCapture capture =
        (with ? *with : tessellator()).capture_curve({curve, spec}, options);
    const Report report = check_capture(spline, capture, options, label);
    EXPECT_EQ(report.violations, 0u) << report.first_violation;
    EXPECT_EQ(capture.clamped_segments, 0u) << label;
    return report;
  }

 private:
  static std::unique_ptr<gpu::Tessellator> tessellator_;
  static std::unique_ptr<gpu::Tessellator> low_level_;
};

std::unique_ptr<gpu::Tessellator> TessellatorTest::tessellator_;
std::unique_ptr<gpu::Tessellator> TessellatorTest::low_level_;

SubdivisionOptions max_length(double length) {
  SubdivisionOptions options;
  options.mode = SubdivisionMode::MaxLength;
  options.length = length;
  return options;
}

SubdivisionOptions flatness(double tolerance) {
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Flatness;
  options.tolerance = tolerance;
  return options;
}

TEST_F(TessellatorTest, captured_vertices_match_reference_within_bound_in_every_basis) {
  Report worst;
  std::uint64_t seed = 500;
  for (BasisType basis : kAllBases) {
    for (bool closed : {false, true}) {
      for (double extent : {1.0, 1e3}) {
        const std::size_t n = valid_count(basis, 10, closed);
        const auto points = random_points(n, extent, ++seed);
        const CurveSpec spec{basis, basis == BasisType::CatmullRom ? 0.3 : 0.5, closed};
        const std::string label = std::string(basis_name(basis)) + (closed ? " closed" : " open") +
                                  " extent " + std::to_string(extent);
        for (const SubdivisionOptions& options :
             {max_length(0.2 * extent), flatness(1e-3 * extent)}) {
          worst.merge(capture_and_check(points, spec, options, label));
        }
      }
    }
  }
  std::cout << "[ tess     ] every basis: " << worst.summary() << "\n";
  RecordProperty("accuracy", worst.summary());
}

TEST_F(TessellatorTest, max_length_chords_are_at_most_the_length) {
  const auto points = random_points(12, 5.0, 7);
  Report worst;
  for (BasisType basis : {BasisType::CatmullRom, BasisType::BSpline, BasisType::Natural}) {
    for (double length : {2.0, 0.5, 0.07}) {
      const CurveSpec spec{basis, 0.5, false};
      const Report report =
          capture_and_check(points, spec, max_length(length),
                            std::string(basis_name(basis)) + " L " + std::to_string(length));
      EXPECT_LE(report.worst_chord_ratio, 1.0 + 1e-5);
      EXPECT_GT(report.worst_chord_ratio, 0.3);  // the bound is not wildly loose
      worst.worst_chord_ratio = std::max(worst.worst_chord_ratio, report.worst_chord_ratio);
    }
  }
  std::cout << "[ tess     ] max-length: worst chord " << worst.worst_chord_ratio << " L\n";
}

TEST_F(TessellatorTest, flatness_keeps_the_curve_within_tolerance_of_every_chord) {
  double worst = 0.0;
  std::uint64_t seed = 11;
  for (BasisType basis : {BasisType::CatmullRom, BasisType::Bezier, BasisType::Hermite}) {
    const auto points = random_points(valid_count(basis, 12, true), 5.0, ++seed);
    for (double tolerance : {0.1, 0.003}) {
      const CurveSpec spec{basis, 0.5, true};
      const Report report =
          capture_and_check(points, spec, flatness(tolerance),
                            std::string(basis_name(basis)) + " T " + std::to_string(tolerance));
      EXPECT_LE(report.worst_deviation_ratio, 1.0 + 1e-4);
      worst = std::max(worst, report.worst_deviation_ratio);
    }
  }
  std::cout << "[ tess     ] flatness: worst deviation " << worst << " T\n";
}

TEST_F(TessellatorTest, screen_flatness_keeps_the_curve_within_pixels_of_every_chord) {
  const auto points = random_points(14, 2.0, 21);
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(1.0, -9.0, 4.0), glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0));
  const struct {
    const char* name;
    glm::dmat4 projection;
  } cameras[] = {
      {"perspective", glm::perspective(glm::radians(50.0), 4.0 / 3.0, 0.1, 100.0)},
      {"orthographic", glm::ortho(-3.0, 3.0, -2.25, 2.25, -20.0, 20.0)},
  };
  for (const auto& camera : cameras) {
    for (double pixels : {2.0, 0.25}) {
      SubdivisionOptions options;
      options.mode = SubdivisionMode::ScreenFlatness;
      options.tolerance = pixels;
      options.screen.view_projection = camera.projection * view;
      options.screen.viewport_width = 640;
      options.screen.viewport_height = 480;
      options.screen.min_w = 0.1;
      options.screen.fallback_tolerance = 0.01;
      const Report report =
          capture_and_check(points, CurveSpec{BasisType::CatmullRom, 0.5, false}, options,
                            std::string(camera.name) + " " + std::to_string(pixels) + " px");
      EXPECT_LE(report.worst_deviation_ratio, 1.0 + 1e-4);
      std::cout << "[ tess     ] screen " << camera.name << " " << pixels << " px: worst deviation "
                << report.worst_deviation_ratio << " T, " << report.vertices << " vertices\n";
    }
  }
}

TEST_F(TessellatorTest, adjacent_segments_share_their_end_point_bit_for_bit) {
  // Every basis, open and closed, coordinates with long mantissas far from the origin, where
  // evaluating u = 1 of one segment and u = 0 of the next would differ in the last bits.
  std::uint64_t seed = 900;
  for (BasisType basis : kAllBases) {
    for (bool closed : {false, true}) {
      auto points = random_points(valid_count(basis, 16, closed), 3.0, ++seed);
      for (Vec3& p : points) p += Vec3(1234.567, -890.123, 45.678);
      const CurveSpec spec{basis, 0.37, closed};
      const Report report =
          capture_and_check(points, spec, max_length(0.4),
                            std::string(basis_name(basis)) + (closed ? " closed" : " open"));
      EXPECT_EQ(report.cracks, 0u);
    }
  }
}

TEST_F(TessellatorTest, levels_above_the_device_maximum_are_honoured_not_clamped) {
  const auto points = random_points(8, 10.0, 31);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, true};
  const gpu::ResidentCurve curve(context(), points);
  const Spline spline(points, spec);

  // Several isolines per patch: segments of 64+ lines at the device's maximum level.
  const SubdivisionOptions fine = max_length(0.05);
  const gpu::CurveCapture capture = tessellator().capture_curve({curve, spec}, fine);
  const Report report = check_capture(spline, capture, fine, "fine");
  EXPECT_EQ(report.violations, 0u) << report.first_violation;
  EXPECT_GT(report.most_lines, tessellator().max_level()) << "no segment needed several lines";
  std::cout << "[ tess     ] levels: longest segment " << report.most_lines << " lines (max level "
            << tessellator().max_level() << "), " << report.vertices << " vertices\n";

  // Several pieces (instances) per segment: max level 4 turns 40 lines into 10 isolines of 4,
  // drawn as 3 pieces of at most 4 isolines. The output is the same, bit for bit.
  const SubdivisionOptions coarse = max_length(0.6);
  const gpu::CurveCapture reference_capture = tessellator().capture_curve({curve, spec}, coarse);
  const gpu::CurveCapture pieces = low_level().capture_curve({curve, spec}, coarse);
  const Report pieces_report = check_capture(spline, pieces, coarse, "max level 4");
  EXPECT_EQ(pieces_report.violations, 0u) << pieces_report.first_violation;
  EXPECT_GT(pieces.max_instances, 1u);
  EXPECT_GT(pieces_report.most_lines, 16u) << "no segment needed several pieces";
  ASSERT_EQ(pieces.vertices.size(), reference_capture.vertices.size());
  EXPECT_EQ(std::memcmp(pieces.vertices.data(), reference_capture.vertices.data(),
                        pieces.vertices.size() * sizeof(gpu::TessVertex)),
            0);
  EXPECT_EQ(pieces.counts, reference_capture.counts);
}

TEST_F(TessellatorTest, polyline_has_the_rows_of_the_cpu_subdivision) {
  const auto points = random_points(9, 4.0, 41);
  for (bool closed : {false, true}) {
    const CurveSpec spec{BasisType::BSpline, 0.5, closed};
    const Spline spline(points, spec);
    const gpu::ResidentCurve curve(context(), points);
    const SubdivisionOptions options = flatness(0.01);
    const gpu::CurveCapture capture = tessellator().capture_curve({curve, spec}, options);
    const Subdivision cpu = subdivide(ReferenceEvaluator(spline), closed, options);
    const std::vector<gpu::TessVertex> rows = capture.polyline();
    ASSERT_EQ(rows.size(), cpu.vertices.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
      EXPECT_EQ(rows[r].segment, cpu.vertices[r].segment) << "row " << r;
      EXPECT_NEAR(rows[r].u, cpu.vertices[r].u, 1e-7) << "row " << r;
    }
  }
}

TEST_F(TessellatorTest, gives_the_compute_subdividers_vertices_bit_for_bit) {
  // The two GPU paths share the bounds (shared/bounds.glsl mirrors subdivide_common.glsl) and
  // the evaluation: same counts, same u, same positions, end points included.
  gpu::Subdivider subdivider(context());
  std::uint64_t compared = 0;
  std::uint64_t seed = 80;
  for (BasisType basis : {BasisType::CatmullRom, BasisType::Natural, BasisType::Bezier}) {
    for (bool closed : {false, true}) {
      const auto points = random_points(valid_count(basis, 14, closed), 3.0, ++seed);
      const CurveSpec spec{basis, 0.5, closed};
      const gpu::ResidentCurve curve(context(), points);
      for (const SubdivisionOptions& options : {max_length(0.1), flatness(0.002)}) {
        const std::vector<gpu::TessVertex> rows =
            tessellator().capture_curve({curve, spec}, options).polyline();
        const std::vector<gpu::GpuVertex> want =
            gpu::subdivide_all(subdivider, {curve, spec}, options);
        ASSERT_EQ(rows.size(), want.size()) << basis_name(basis);
        for (std::size_t r = 0; r < rows.size(); ++r) {
          ASSERT_EQ(rows[r].segment, want[r].segment) << basis_name(basis) << " row " << r;
          ASSERT_EQ(std::memcmp(&rows[r].u, &want[r].u, sizeof(float)), 0)
              << basis_name(basis) << " row " << r;
          ASSERT_TRUE(same_bits(rows[r].position, want[r].position))
              << basis_name(basis) << " row " << r << ": " << describe(vec_of(rows[r].position))
              << " vs " << describe(vec_of(want[r].position));
        }
        compared += rows.size();
      }
    }
  }
  std::cout << "[ tess     ] " << compared << " vertices equal to the subdivider's\n";
}

struct TubeReport {
  std::uint64_t vertices = 0;
  std::uint64_t violations = 0;
  std::string first_violation;
  double radius_error = 0.0;   // worst | |v - c| - |profile| | / |profile|
  double along_tangent = 0.0;  // worst |(v - c) . t| / |v - c|
  void violation(const std::string& text) {
    if (violations++ == 0) first_violation = text;
  }
};

// Every tube vertex at its profile point's distance from the curve, in the plane normal to
// the tangent, with a unit normal; rings complete; neighbouring rings identical.
TubeReport check_tube(const Spline& spline, const gpu::TubeCapture& tube, bool shared_ends,
                      const std::string& label) {
  const ReferenceEvaluator reference(spline);
  TubeReport report;
  const std::size_t segments = spline.segment_count();
  const auto r = static_cast<std::uint32_t>(tube.profile.size());
  EXPECT_EQ(tube.ring, r + 1);
  for (std::size_t k = 0; k < segments; ++k) {
    for (std::uint32_t i = 0; i <= tube.counts[k]; ++i) {
      for (std::uint32_t j = 0; j <= r; ++j) {
        const gpu::TubeVertex& v = tube.at(k, i, j);
        ++report.vertices;
        const std::string where = label + " segment " + std::to_string(k) + " ring " +
                                  std::to_string(i) + " vertex " + std::to_string(j);
        if (v.segment != k || v.around != j) {
          report.violation(where + ": slot holds segment " + std::to_string(v.segment) +
                           " vertex " + std::to_string(v.around));
          continue;
        }
        const CurvePoint c = reference.at(k, v.u);
        const Vec3 offset = vec_of(v.position) - c.position;
        const glm::dvec4 q = tube.profile[j % r];
        const double want = std::hypot(q.x, q.y);
        const double got = glm::length(offset);
        // Float rounding of the centre and the frame: relative to the centre's magnitude.
        const double tolerance = 1e-5 * (want + max_coordinate(c.position) + 1.0);
        const double radius_error = std::abs(got - want);
        report.radius_error = std::max(report.radius_error, radius_error / want);
        if (!(radius_error <= tolerance)) {
          report.violation(where + ": " + std::to_string(got) + " from the curve, profile says " +
                           std::to_string(want));
        }
        // Where the tangent vanishes (repeated points) the frame falls back: no lean to check.
        const bool has_tangent = glm::length(c.d1) > 1e-9 * (max_coordinate(c.position) + 1.0);
        const double along =
            has_tangent ? std::abs(glm::dot(offset, glm::normalize(c.d1))) / got : 0.0;
        report.along_tangent = std::max(report.along_tangent, along);
        if (!(along <= 1e-3)) {
          report.violation(where + ": the section leans along the tangent by " +
                           std::to_string(along));
        }
        const double normal_length = glm::length(vec_of(v.normal));
        if (!(std::abs(normal_length - 1.0) <= 1e-5)) {
          report.violation(where + ": normal of length " + std::to_string(normal_length));
        }
        if (j == r && !same_bits(v.position, tube.at(k, i, 0).position)) {
          report.violation(where + ": the seam does not close");
        }
      }
    }
  }
  if (shared_ends) {
    const std::size_t joins = spline.spec().closed ? segments : segments - 1;
    for (std::size_t k = 0; k < joins; ++k) {
      const std::size_t next = (k + 1) % segments;
      for (std::uint32_t j = 0; j <= r; ++j) {
        if (!same_bits(tube.at(k, tube.counts[k], j).position, tube.at(next, 0, j).position)) {
          report.violation(label + ": the end ring of segment " + std::to_string(k) +
                           " and the start ring of " + std::to_string(next) + " differ at " +
                           std::to_string(j));
          break;
        }
      }
    }
  }
  return report;
}

TEST_F(TessellatorTest, tube_vertices_lie_on_the_cross_section_around_the_curve) {
  const auto points = random_points(10, 4.0, 51);
  for (BasisType basis : {BasisType::CatmullRom, BasisType::Natural, BasisType::BSpline}) {
    for (gpu::ProfileShape shape :
         {gpu::ProfileShape::Circle, gpu::ProfileShape::Square, gpu::ProfileShape::Rail}) {
      const CurveSpec spec{basis, 0.5, basis != BasisType::Natural};
      const Spline spline(points, spec);
      const gpu::ResidentCurve curve(context(), points);
      gpu::TubeOptions tube;
      tube.shape = shape;
      tube.radius = 0.15;
      tube.sides = 10;
      tube.offset = shape == gpu::ProfileShape::Rail ? glm::dvec2(0.4, 0.1) : glm::dvec2(0.0);
      const gpu::TubeCapture capture =
          tessellator().capture_tube({curve, spec}, max_length(0.5), tube);
      const std::string label =
          std::string(basis_name(basis)) + " shape " + std::to_string(static_cast<int>(shape));
      const TubeReport report = check_tube(spline, capture, true, label);
      EXPECT_EQ(report.violations, 0u) << report.first_violation;
      EXPECT_GT(report.vertices, 100u);
      std::cout << "[ tess     ] tube " << label << ": " << report.vertices
                << " vertices, worst radius error " << report.radius_error << ", worst lean "
                << report.along_tangent << "\n";
    }
  }
}

TEST_F(TessellatorTest, tube_follows_the_engine_supplied_knot_normals) {
  // A helix: its knot normals point at the axis; the tube's "up" must follow them exactly at
  // the knots, and every vertex stays on the circle.
  std::vector<Vec3> points;
  for (int i = 0; i < 16; ++i) {
    const double a = 0.6 * i;
    points.emplace_back(3.0 * std::cos(a), 3.0 * std::sin(a), 0.4 * i);
  }
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const Spline spline(points, spec);
  const ReferenceEvaluator reference(spline);
  const gpu::ResidentCurve curve(context(), points);
  gpu::TubeOptions tube;
  tube.shape = gpu::ProfileShape::Rail;
  tube.radius = 0.2;
  for (std::size_t k = 0; k <= spline.segment_count(); ++k) {
    const CurvePoint c =
        k < spline.segment_count() ? reference.at(k, 0.0) : reference.at(k - 1, 1.0);
    tube.knot_normals.push_back(Vec3(-c.position.x, -c.position.y, 0.0));  // towards the axis
  }
  const gpu::TubeCapture capture = tessellator().capture_tube({curve, spec}, max_length(0.3), tube);
  const TubeReport report = check_tube(spline, capture, true, "helix rail");
  EXPECT_EQ(report.violations, 0u) << report.first_violation;
  // At each knot the profile's top (the head's centre line, (0, r)) lies along the normal.
  for (std::size_t k = 0; k < spline.segment_count(); ++k) {
    const CurvePoint c = reference.at(k, 0.0);
    const Vec3 t = glm::normalize(c.d1);
    Vec3 n = tube.knot_normals[k] - glm::dot(tube.knot_normals[k], t) * t;
    n = glm::normalize(n);
    // Profile vertices 6 and 7 are the head's top edge (r, r) -> (-r, r): their midpoint is r up.
    const Vec3 top =
        0.5 * (vec_of(capture.at(k, 0, 6).position) + vec_of(capture.at(k, 0, 7).position));
    const Vec3 up = glm::normalize(top - c.position);
    EXPECT_GT(glm::dot(up, n), 1.0 - 1e-5) << "segment " << k;
  }

  EXPECT_ERROR(
      {
        gpu::TubeOptions wrong = tube;
        wrong.knot_normals.pop_back();
        (void)tessellator().capture_tube({curve, spec}, max_length(0.3), wrong);
      },
      vks::ErrorCode::BadInput);
}

TEST_F(TessellatorTest, every_course_track_tessellates_within_bound_and_guarantees) {
  const fs::path folder = fs::path(VKS_USC_TRACKS) / "splines";
  if (!fs::is_directory(folder)) {
    if (running_in_ci()) FAIL() << "CI=true and no course tracks at " << folder;
    GTEST_SKIP() << "no course tracks at " << folder;
  }
  std::size_t tracks = 0;
  Report worst;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".sp") continue;
    const Track track = load_track(entry.path());
    ++tracks;
    for (const Curve& curve_data : track.curves) {
      // Catmull-Rom, the course's basis, by max length (a 200th of the track's extent) and by
      // flatness; a tube along it.
      Vec3 lo(curve_data.points.front()), hi(lo);
      for (const Vec3& p : curve_data.points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
      const double extent = std::max(glm::length(hi - lo), 1e-3);
      const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
      if (point_count_error(spec.basis, curve_data.points.size(), false)) continue;
      const std::string name = entry.path().filename().string();
      for (const SubdivisionOptions& options :
           {max_length(extent / 200), flatness(extent / 2000)}) {
        worst.merge(capture_and_check(curve_data.points, spec, options, name));
      }
      const Spline spline(curve_data.points, spec);
      const gpu::ResidentCurve curve(context(), curve_data.points);
      gpu::TubeOptions tube;
      tube.radius = extent / 300;
      const gpu::TubeCapture capture =
          tessellator().capture_tube({curve, spec}, max_length(extent / 100), tube);
      const TubeReport tube_report = check_tube(spline, capture, true, name + " tube");
      EXPECT_EQ(tube_report.violations, 0u) << tube_report.first_violation;
    }
  }
  EXPECT_GE(tracks, 1u);
  std::cout << "[ tess     ] " << tracks << " course tracks: " << worst.summary() << "\n";
  RecordProperty("tracks", worst.summary());
}

TEST_F(TessellatorTest, renders_the_curve_and_the_tube_where_the_camera_says) {
  // A circle of radius 2 in the plane z = 0, seen from above: an orthographic camera maps
  // x, y in [-3, 3] to the 128 x 128 target (Vulkan's y points down the image).
  std::vector<Vec3> points;
  for (int i = 0; i < 12; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 12;
    points.emplace_back(2.0 * std::cos(a), 2.0 * std::sin(a), 0.0);
  }
  const CurveSpec spec{BasisType::CatmullRom, 0.5, true};
  const gpu::ResidentCurve curve(context(), points);
  gpu::RenderOptions view;
  view.width = view.height = 128;
  view.view_projection = glm::dmat4(1.0 / 3, 0, 0, 0,   // column 0
                                    0, -1.0 / 3, 0, 0,  // column 1 (y flipped)
                                    0, 0, -0.1, 0,      // column 2 (up is nearer)
                                    0, 0, 0.5, 1);      // column 3
  auto lit = [&](const gpu::RenderedFrame& frame, double x, double y) {
    const int px = static_cast<int>((x / 3.0 + 1.0) * 64.0);
    const int py = static_cast<int>((-y / 3.0 + 1.0) * 64.0);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const std::size_t at = (static_cast<std::size_t>(py + dy) * 128 + (px + dx)) * 4;
        if (frame.rgba[at] > 100) return true;  // the curve's colour has red 255
      }
    }
    return false;
  };
  for (bool as_tube : {false, true}) {
    gpu::TubeOptions tube;
    tube.radius = 0.1;
    const gpu::RenderedFrame frame =
        tessellator().render({curve, spec}, max_length(0.1), view, as_tube ? &tube : nullptr);
    ASSERT_EQ(frame.rgba.size(), 128u * 128u * 4u);
    EXPECT_TRUE(lit(frame, 2.0, 0.0) && lit(frame, 0.0, 2.0) && lit(frame, -2.0, 0.0) &&
                lit(frame, 0.0, -2.0))
        << (as_tube ? "tube" : "curve") << " missing where the circle projects";
    EXPECT_FALSE(lit(frame, 0.0, 0.0)) << "the centre should be background";
    EXPECT_FALSE(lit(frame, 2.8, 2.8)) << "the corner should be background";
  }
}

TEST_F(TessellatorTest, refuses_what_it_cannot_tessellate) {
  const auto points = random_points(6, 1.0, 61);
  const gpu::ResidentCurve curve(context(), points);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  SubdivisionOptions recursive;
  recursive.mode = SubdivisionMode::Recursive;
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, recursive),
               vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, max_length(0.0)),
               vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, flatness(std::nan(""))),
               vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, max_length(1e-60)),
               vks::ErrorCode::BadInput);                 // not a positive float32
  const CurveSpec bezier{BasisType::Bezier, 0.5, false};  // 6 points are not 3m + 1
  EXPECT_THROW((void)tessellator().capture_curve({curve, bezier}, max_length(0.1)), SplineError);
  SubdivisionOptions too_many = max_length(1e-4);
  too_many.max_vertices = 1000;
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, too_many),
               vks::ErrorCode::LimitExceeded);
  gpu::TubeOptions tube;
  tube.sides = 2;
  EXPECT_ERROR((void)tessellator().capture_tube({curve, spec}, max_length(0.1), tube),
               vks::ErrorCode::BadInput);
  tube.sides = 65;
  EXPECT_ERROR((void)tessellator().capture_tube({curve, spec}, max_length(0.1), tube),
               vks::ErrorCode::BadInput);
}

TEST_F(TessellatorTest, tessellation_uploads_no_control_points) {
  const auto points = random_points(20, 1.0, 71);
  const gpu::ResidentCurve curve(context(), points);
  // The tessellator's construction uploads its constant tables (the natural solve's pivots)
  // once; what is counted from here on would be data of the curve.
  gpu::Tessellator& path = tessellator();
  const std::uint64_t before = context().bytes_uploaded();
  for (BasisType basis : {BasisType::CatmullRom, BasisType::Natural}) {
    (void)path.capture_curve({curve, CurveSpec{basis, 0.5, false}}, max_length(0.2));
    (void)path.capture_tube({curve, CurveSpec{basis, 0.5, true}}, flatness(0.01),
                            gpu::TubeOptions{});
  }
  EXPECT_EQ(context().bytes_uploaded(), before);
}

// Not a check: the figures of docs/TESSELLATION.md (vertices and time per frame of this path
// against the compute evaluator with as many vertices, on the same curve).
// Asserts nothing, so it is not part of the suite; run it by hand:
//   gpu_tests --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_reports_time_per_frame*'
TEST_F(TessellatorTest, DISABLED_reports_time_per_frame_against_the_compute_evaluator) {
  const fs::path showcase = fs::path(VKS_SOURCE_DIR) / "tracks" / "showcase.json";
  const fs::path good_ride = fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp";
  struct Run {
    fs::path file;
    double length;
  };
  std::vector<Run> runs = {{showcase, 0.25}, {showcase, 0.05}};
  if (fs::exists(good_ride)) runs.push_back({good_ride, 0.01});
  for (const Run& run : runs) {
    if (!fs::exists(run.file)) continue;
    const Track track = load_track(run.file);
    const Curve& data = track.curves.front();
    const CurveSpec spec = data.spec_from_file() ? data.uniform_spec() : CurveSpec{};
    const gpu::ResidentCurve curve(context(), data.points);
    const SubdivisionOptions options = max_length(run.length);
    const gpu::CurveCapture capture = tessellator().capture_curve({curve, spec}, options);
    // Seen from above, the track filling a 256 x 256 target: the frame rasterizes too.
    Vec3 lo(data.points.front()), hi(lo);
    for (const Vec3& p : data.points) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const Vec3 centre = 0.5 * (lo + hi);
    const double half = 0.55 * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3});
    gpu::RenderOptions view;
    view.width = view.height = 256;
    view.repetitions = 3;
    view.read_pixels = false;
    view.view_projection =
        glm::dmat4(1.0 / half, 0, 0, 0, 0, -1.0 / half, 0, 0, 0, 0, -0.25 / half, 0,
                   -centre.x / half, centre.y / half, 0.5 + 0.25 * centre.z / half, 1);
    const gpu::RenderedFrame frame = tessellator().render({curve, spec}, options, view);
    gpu::TubeOptions tube;
    tube.radius = 0.3;
    tube.sides = 8;
    const gpu::RenderedFrame tube_frame = tessellator().render({curve, spec}, options, view, &tube);

    const std::size_t segments = capture.counts.size();
    const std::uint64_t lines = capture.vertices.size() - segments;  // n_k + 1 vertices each
    // The compute evaluator at the same number of vertices: N uniform samples per segment.
    const auto per_segment = static_cast<std::uint32_t>((lines + segments - 1) / segments);
    const gpu::detail::DispatchTiming compute = gpu::detail::time_sampling(
        evaluator(), {curve, spec}, std::max(per_segment, 1u), gpu::detail::Kernel::Evaluate, 3);
    const std::uint64_t tube_vertices = (lines + segments) * (tube.sides + 1);
    std::printf(
        "[ tess     ] %s L %.3g: %zu segments, %llu lines (%u draws); tess curve %.3f ms "
        "(count %.3f + draw %.3f), tube (%llu vertices) %.3f ms; compute evaluate %llu "
        "samples %.3f ms\n",
        run.file.filename().string().c_str(), run.length, segments,
        static_cast<unsigned long long>(lines), frame.draws, frame.timing.frame_ns() * 1e-6,
        frame.timing.count_ns * 1e-6, frame.timing.draw_ns * 1e-6,
        static_cast<unsigned long long>(tube_vertices), tube_frame.timing.frame_ns() * 1e-6,
        static_cast<unsigned long long>(compute.samples),
        (compute.has_timestamps ? compute.gpu_ns : compute.wall_ns) * 1e-6);
  }
}

}  // namespace
}  // namespace vks::gpu_test

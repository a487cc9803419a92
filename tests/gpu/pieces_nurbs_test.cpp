// NURBS on the GPU (gpu::ResidentPieces::nurbs): degree 1..7 with clamped, unclamped,
// non-uniform and periodic knots and weights from 1 to 1e-3..1e3, every GPU piece point and
// sample against its own derived float32 bound (pieces_bound.hpp) around the double
// reference; the upload-once rule; the NURBS circle on the circle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "local_frame.hpp"
#include "nurbs_cases.hpp"
#include "pieces_check.hpp"
#include "pieces_fixture.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/track.hpp"
#include "vkspline/gpu/subdivider.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(PiecesTest, nurbs_pieces_and_samples_within_the_derived_bound) {
  std::map<int, PiecesReport> by_degree;
  std::map<std::string, PiecesReport> by_weights;
  std::uint64_t seed = 1;
  for (int degree : {1, 2, 3, 4, 5, 7}) {
    for (Knots kind : {Knots::Clamped, Knots::Unclamped, Knots::NonUniform, Knots::Periodic}) {
      for (Weights weights : {Weights::One, Weights::Mild, Weights::Extreme}) {
        for (int repeat = 0; repeat < 2; ++repeat) {
          const NurbsCase c =
              make_case(degree, kind, weights, 12 + static_cast<std::size_t>(degree), seed++);
          const gpu::ResidentPieces resident =
              gpu::ResidentPieces::nurbs(context(), c.curve, c.closed);
          // In the GPU's frame: the pieces are relative to the curve's origin.
          const PiecesBound bound = PiecesBound::nurbs(local_nurbs(c.curve, resident.origin()));
          const PiecesReport w = check_pieces(evaluator(), resident, bound, 33, c.label);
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
  const NurbsCase c = make_case(3, Knots::NonUniform, Weights::Mild, 40, 99);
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
    const PiecesReport w = check_pieces(evaluator(), resident, bound, 1000, name);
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

}  // namespace
}  // namespace vks::gpu_test

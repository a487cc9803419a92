// Parameterized Catmull-Rom on the GPU (gpu::ResidentPieces::catmull_rom): alpha 0.25,
// centripetal and chordal, open and closed, on random, very unevenly spaced and repeated
// points, every GPU piece point and sample against its derived float32 bound; the points stay
// resident (no upload).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <vector>

#include "nurbs_cases.hpp"
#include "pieces_check.hpp"
#include "pieces_fixture.hpp"
#include "vkspline/core/catmull_rom_param.hpp"
#include "vkspline/gpu/resident_curve.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(PiecesTest, catmull_rom_alpha_within_the_derived_bound) {
  PiecesReport all;
  std::map<double, PiecesReport> by_alpha;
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
        const PiecesReport w = check_pieces(evaluator(), resident, bound, 29, label.str());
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

}  // namespace
}  // namespace vks::gpu_test

// A uniform cubic as pieces on the GPU (gpu::ResidentPieces::bezier), what the geometry
// queries read: every basis but Natural (whose tangents carry a bound of their own,
// error_bound.hpp), open and closed, every piece point and sample against the derived float32
// bound of PiecesBound::bezier; the points stay resident (nothing uploaded).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>
#include <vector>

#include "nurbs_cases.hpp"
#include "pieces_check.hpp"
#include "pieces_fixture.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/resident_curve.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(PiecesTest, uniform_cubics_as_bezier_pieces_within_the_derived_bound) {
  PiecesReport all;
  std::uint64_t seed = 900;
  for (BasisType basis : kAllBases) {
    if (basis == BasisType::Natural) continue;
    for (bool closed : {false, true}) {
      std::mt19937_64 rng(seed++);
      std::vector<Vec3> points;
      // 25 for an open Bezier curve (3m + 1), 24 otherwise (Hermite pairs, closed Bezier 3m).
      const int n = basis == BasisType::Bezier && !closed ? 25 : 24;
      for (int i = 0; i < n; ++i) {
        points.push_back(Vec3(random_float(rng, -10, 10), random_float(rng, -10, 10),
                              random_float(rng, -10, 10)));
      }
      const CurveSpec spec{basis, 0.4, closed};
      const Spline spline(points, spec);
      const gpu::ResidentCurve curve(context(), points);
      const std::uint64_t before = context().bytes_uploaded();
      const gpu::ResidentPieces resident = gpu::ResidentPieces::bezier({curve, spec});
      EXPECT_EQ(context().bytes_uploaded(), before) << "the points are resident";
      EXPECT_EQ(resident.piece_count(), spline.segment_count());
      EXPECT_EQ(resident.closed(), closed);
      EXPECT_FALSE(resident.rational());
      std::ostringstream label;
      label << basis_name(basis) << (closed ? ", closed" : ", open");
      const PiecesReport w =
          check_pieces(evaluator(), resident, PiecesBound::bezier(spline), 17, label.str());
      std::printf(
          "%s as Bezier pieces: points %.3f, positions %.3f, derivatives %.3f of the bound\n",
          label.str().c_str(), w.piece_units, w.position_units, w.derivative_units);
      all.merge(w);
    }
  }
  EXPECT_EQ(all.violations, 0u) << all.first_violation;
  EXPECT_GT(all.samples, 0u);
}

TEST_F(PiecesTest, bezier_pieces_of_pieces_are_refused) {
  std::vector<Vec3> points;
  for (int i = 0; i < 6; ++i) points.push_back(Vec3(i, i * i, 0.0));
  const gpu::ResidentCurve curve(context(), points);
  const gpu::ResidentPieces pieces = gpu::ResidentPieces::catmull_rom(curve, 0.5, false);
  EXPECT_THROW(gpu::ResidentPieces::bezier(pieces), Error);
}

}  // namespace
}  // namespace vks::gpu_test

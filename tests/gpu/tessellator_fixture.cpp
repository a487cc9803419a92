#include "tessellator_fixture.hpp"

#include <random>

namespace vks::gpu_test {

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

std::vector<Vec3> random_points_mt64(std::size_t n, double extent, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i)
    points.push_back(extent * Vec3(unit(rng), unit(rng), unit(rng)));
  return points;
}

}  // namespace vks::gpu_test

#include "pieces_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace vks::gpu_test {
namespace {

void note(PiecesReport& worst, double error, double bound, double& slot, const std::string& what) {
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

}  // namespace

PiecesReport check_pieces(gpu::Evaluator& evaluator, const gpu::ResidentPieces& resident,
                          const PiecesBound& bound, std::uint32_t n, const std::string& label) {
  PiecesReport worst;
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

}  // namespace vks::gpu_test

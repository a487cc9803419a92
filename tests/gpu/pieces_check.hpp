// The GPU's pieces (gpu::ResidentPieces) and their samples checked against the derived float32
// bound of pieces_bound.hpp around the double reference: every homogeneous piece point, and
// every sample's position and derivative, in units of its own bound.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "pieces_bound.hpp"
#include "vkspline/gpu/evaluator.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu_test {

struct PiecesReport {
  double piece_units = 0.0;        // |Q^ - Q| / E
  double position_units = 0.0;     // |C^ - C| / bound
  double derivative_units = 0.0;   // |C'^ - C'| / bound
  double position_relative = 0.0;  // |C^ - C| / max |C|
  std::uint64_t samples = 0;
  std::uint64_t violations = 0;
  std::string first_violation;

  void merge(const PiecesReport& o) {
    piece_units = std::max(piece_units, o.piece_units);
    position_units = std::max(position_units, o.position_units);
    derivative_units = std::max(derivative_units, o.derivative_units);
    position_relative = std::max(position_relative, o.position_relative);
    samples += o.samples;
    violations += o.violations;
    if (first_violation.empty()) first_violation = o.first_violation;
  }
};

// The GPU pieces and the samples of `resident` (N = n a piece) against `bound`.
PiecesReport check_pieces(gpu::Evaluator& evaluator, const gpu::ResidentPieces& resident,
                          const PiecesBound& bound, std::uint32_t n, const std::string& label);

}  // namespace vks::gpu_test

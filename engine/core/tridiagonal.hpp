// Tridiagonal and cyclic tridiagonal solves with vector right-hand sides, in double.
#pragma once

#include <span>
#include <vector>

#include "vkspline/core/vec.hpp"

namespace vks {

// Solves a_i x_{i-1} + b_i x_i + c_i x_{i+1} = d_i (a_0 and c_{n-1} unused) by the Thomas
// algorithm. The caller guarantees diagonal dominance (every system in this project has it).
std::vector<Vec3> solve_tridiagonal(std::span<const double> a, std::span<const double> b,
                                    std::span<const double> c, std::span<const Vec3> d);

// The cyclic system: as above, plus a_0 couples x_0 to x_{n-1} and c_{n-1} couples x_{n-1}
// to x_0. Solved by the Sherman-Morrison correction of two Thomas solves. n >= 3.
std::vector<Vec3> solve_cyclic_tridiagonal(std::span<const double> a, std::span<const double> b,
                                           std::span<const double> c, std::span<const Vec3> d);

}  // namespace vks

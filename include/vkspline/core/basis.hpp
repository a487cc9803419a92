// The uniform cubic bases: their matrices, their gather rules and their point-count rules.
//
// Every uniform cubic segment is p(u) = [u^3 u^2 u 1] . B . G for u in [0, 1]; only the 4x4
// basis matrix B and the rule that gathers G from the control points differ between types.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace vks {

// The numeric values are part of the GPU interface (shaders/shared): do not reorder.
enum class BasisType : std::uint32_t {
  Hermite = 0,     // points alternate position, tangent: p0, t0, p1, t1, ...
  Bezier = 1,      // segment k uses points 3k .. 3k+3
  CatmullRom = 2,  // segment k uses points k .. k+3 and runs from point k+1 to k+2
  BSpline = 3,     // uniform cubic B-spline, segment k uses points k .. k+3
  Natural = 4,     // interpolating C2 cubic with uniform knots (tridiagonal solve)
};

// Every basis, in the enum's order: the tests, the benchmarks and the demo sweep this list.
inline constexpr std::array<BasisType, 5> kAllBases = {BasisType::Hermite, BasisType::Bezier,
                                                       BasisType::CatmullRom, BasisType::BSpline,
                                                       BasisType::Natural};

namespace detail {
// True when kAllBases lists `basis` at the index of its numeric value. The switch has a case
// for every enumerator and no default, so a new basis fails the build (-Wswitch) here until it
// is added to the switch, and the static_assert below until it is in kAllBases.
constexpr bool listed_in_all_bases(BasisType basis) {
  switch (basis) {
    case BasisType::Hermite:
    case BasisType::Bezier:
    case BasisType::CatmullRom:
    case BasisType::BSpline:
    case BasisType::Natural: {
      const auto index = static_cast<std::uint32_t>(basis);
      return index < kAllBases.size() && kAllBases[index] == basis;
    }
  }
  return true;  // not an enumerator
}
constexpr bool all_bases_lists_every_basis() {
  for (std::uint32_t value = 0; value < 256; ++value) {
    if (!listed_in_all_bases(static_cast<BasisType>(value))) return false;
  }
  return true;
}
}  // namespace detail
static_assert(detail::all_bases_lists_every_basis(),
              "kAllBases must list every BasisType, at the index of its value");

inline constexpr double kDefaultTension = 0.5;

// The command-line names: hermite, bezier, catmull-rom, bspline, natural.
std::string_view basis_name(BasisType basis);
// Accepts the names above (case-insensitive); nullopt for anything else.
std::optional<BasisType> parse_basis(std::string_view name);
// "hermite, bezier, catmull-rom, bspline, natural", for help and error texts.
std::string basis_name_list();

// B as a GLM matrix: m[col][row], so that (row vector U) * B gives the four weights.
// Natural returns the Hermite matrix: a natural segment is the Hermite segment
// (p_k, p_k+1, D_k, D_k+1) with the solved tangents D.
glm::dmat4 basis_matrix(BasisType basis, double tension = kDefaultTension);

// How segment k gathers G: row r of G is element (stride * k + offsets[r]) mod n of the
// gather source. The source is the point list, except for Natural, whose source is the
// interleaved list p0, D0, p1, D1, ... of points and solved tangents (so it gathers exactly
// like Hermite).
struct GatherRule {
  std::uint32_t stride;
  std::array<std::uint32_t, 4> offsets;
};
GatherRule gather_rule(BasisType basis);

// The fewest control points a curve of this basis can have.
std::size_t min_points(BasisType basis, bool closed);
// Why n points cannot form a curve of this basis (too few, or a count the basis cannot
// split into whole segments), or nullopt when they can.
std::optional<std::string> point_count_error(BasisType basis, std::size_t n, bool closed);
// Segments a valid point count gives (see the contract in README.md, "How points become
// segments"). Precondition: point_count_error(basis, n, closed) is nullopt.
std::size_t segment_count(BasisType basis, std::size_t n, bool closed);

}  // namespace vks

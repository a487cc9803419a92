#include "vkspline/core/basis.hpp"

#include <algorithm>
#include <cctype>
#include <glm/matrix.hpp>

#include "basis_matrices.h"

namespace vks {
namespace {

// The shared header lists rows; GLM's constructor takes columns, so transpose once.
glm::dmat4 from_rows(const glm::dmat4& rows_as_columns) {
  return glm::transpose(rows_as_columns);
}

struct NameEntry {
  BasisType basis;
  std::string_view name;
};
constexpr std::array<NameEntry, 5> kNames = {{{BasisType::Hermite, "hermite"},
                                              {BasisType::Bezier, "bezier"},
                                              {BasisType::CatmullRom, "catmull-rom"},
                                              {BasisType::BSpline, "bspline"},
                                              {BasisType::Natural, "natural"}}};
// A basis missing here would be named "unknown" and could not be parsed.
constexpr bool names_every_basis() {
  if (kNames.size() != kAllBases.size()) return false;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i].basis != kAllBases[i] || kNames[i].name.empty()) return false;
  }
  return true;
}
static_assert(names_every_basis(), "kNames must name every basis of kAllBases, in its order");

}  // namespace

std::string_view basis_name(BasisType basis) {
  for (const auto& entry : kNames) {
    if (entry.basis == basis) return entry.name;
  }
  return "unknown";
}

std::optional<BasisType> parse_basis(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& entry : kNames) {
    if (entry.name == lower) return entry.basis;
  }
  return std::nullopt;
}

std::string basis_name_list() {
  std::string out;
  for (const auto& entry : kNames) {
    if (!out.empty()) out += ", ";
    out += entry.name;
  }
  return out;
}

glm::dmat4 basis_matrix(BasisType basis, double tension) {
  switch (basis) {
    case BasisType::Hermite:
    case BasisType::Natural:
      return from_rows(glm::dmat4(VKS_HERMITE_ROWS));
    case BasisType::Bezier:
      return from_rows(glm::dmat4(VKS_BEZIER_ROWS));
    case BasisType::CatmullRom:
      return tension * from_rows(glm::dmat4(VKS_CATMULL_ROM_K1_ROWS)) +
             from_rows(glm::dmat4(VKS_CATMULL_ROM_K0_ROWS));
    case BasisType::BSpline:
      return from_rows(glm::dmat4(VKS_BSPLINE_ROWS_TIMES_6)) / 6.0;
  }
  return glm::dmat4(0.0);
}

GatherRule gather_rule(BasisType basis) {
  switch (basis) {
    case BasisType::Hermite:
    case BasisType::Natural:
      return {2, {0, 2, 1, 3}};  // (p_k, p_k+1, t_k, t_k+1) from p0, t0, p1, t1, ...
    case BasisType::Bezier:
      return {3, {0, 1, 2, 3}};
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return {1, {0, 1, 2, 3}};
  }
  return {0, {0, 0, 0, 0}};
}

std::size_t min_points(BasisType basis, bool closed) {
  switch (basis) {
    case BasisType::Hermite:
      return 4;  // two positions and their tangents
    case BasisType::Bezier:
      return closed ? 3 : 4;
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return closed ? 3 : 4;
    case BasisType::Natural:
      return closed ? 3 : 2;
  }
  return 4;
}

std::optional<std::string> point_count_error(BasisType basis, std::size_t n, bool closed) {
  const std::size_t min = min_points(basis, closed);
  const std::string kind =
      std::string(closed ? "a closed " : "an open ") + std::string(basis_name(basis)) + " curve";
  if (n < min) {
    return kind + " needs at least " + std::to_string(min) + " control points, got " +
           std::to_string(n);
  }
  if (basis == BasisType::Bezier) {
    if (!closed && (n - 1) % 3 != 0) {
      return kind + " needs 3m+1 control points (4, 7, 10, ...), got " + std::to_string(n);
    }
    if (closed && n % 3 != 0) {
      return kind + " needs 3m control points (3, 6, 9, ...), got " + std::to_string(n);
    }
  }
  if (basis == BasisType::Hermite && n % 2 != 0) {
    return kind + " needs an even number of points (position, tangent pairs), got " +
           std::to_string(n);
  }
  return std::nullopt;
}

std::size_t segment_count(BasisType basis, std::size_t n, bool closed) {
  switch (basis) {
    case BasisType::Hermite:
      return closed ? n / 2 : n / 2 - 1;
    case BasisType::Bezier:
      return closed ? n / 3 : (n - 1) / 3;
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return closed ? n : n - 3;
    case BasisType::Natural:
      return closed ? n : n - 1;
  }
  return 0;
}

}  // namespace vks

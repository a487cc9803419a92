#include "subdivision_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vks::gpu_test {

std::size_t ambiguity_cap(double expected) {
  return static_cast<std::size_t>(expected + 4.0 * std::sqrt(expected) + 2.0);
}

std::string SubdivisionReport::summary() const {
  char text[400];
  if (decisions > 0) {
    std::snprintf(text, sizeof(text),
                  "%zu segments, %zu with an ambiguous decision (%zu differ); %zu of %zu split "
                  "decisions ambiguous; worst position %.3g bound",
                  segments, ambiguous, differing, ambiguous_decisions, decisions, worst_position);
  } else {
    std::snprintf(text, sizeof(text),
                  "%zu segments, %zu ambiguous (at most %zu allowed; %zu differ), worst "
                  "position %.3g bound, worst guarantee %.4g of allowed (%.4g raw)",
                  segments, ambiguous, ambiguity_cap(expected_ambiguous), differing, worst_position,
                  worst_guarantee, worst_raw);
  }
  return text;
}

}  // namespace vks::gpu_test

// The tally of one or many GPU subdivisions checked under the ambiguity policy
// (docs/SUBDIVISION.md): a segment with an ambiguous decision (a count or split float32 can
// take either way, subdivision_mirror.hpp) may differ from the CPU and is counted; any other
// difference is a failure. The number of ambiguous segments is itself capped (ambiguity_cap),
// so that a bound grown too wide, which would excuse any count, fails too.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>

namespace vks::gpu_test {

// How many segments may be ambiguous, independently of the running error bound that decides
// which are (so that a bound grown too wide, which would excuse any count, fails): a count
// x = max(1, ceil(m)) is ambiguous when an integer lies within e of its measure m, and the
// float32 measures (some 30 roundings of coordinates of the curve's own extent) are good to
// kCountAccuracy relative; m falls anywhere between integers, so a segment is ambiguous with
// chance at most 2 kCountAccuracy m. A report allows the sum of those chances, plus a Poisson
// margin of 4 standard deviations and 2 (docs/SUBDIVISION.md measured 0 of 348 per mode).
inline constexpr double kCountAccuracy = 0x1p-16;

std::size_t ambiguity_cap(double expected);

struct SubdivisionReport {
  std::size_t segments = 0;
  std::size_t ambiguous = 0;         // segments with an ambiguous decision
  double expected_ambiguous = 0.0;   // the sum of each segment's chance (kCountAccuracy)
  std::size_t differing = 0;         // ambiguous segments where GPU and CPU differ
  std::size_t count_mismatches = 0;  // unambiguous segments with another count: failures
  std::size_t u_mismatches = 0;      // unambiguous u outside its bound: failures
  std::size_t position_violations = 0;
  std::size_t guarantee_violations = 0;
  std::size_t decisions = 0;  // Recursive: split tests made
  std::size_t ambiguous_decisions = 0;
  double worst_position = 0.0;   // in bound units
  double worst_guarantee = 0.0;  // chord / allowed, deviation / allowed
  double worst_raw = 0.0;        // chord / L or deviation / T, no allowance
  std::string first_failure;

  void fail(const std::string& what) {
    if (first_failure.empty()) first_failure = what;
  }
  void merge(const SubdivisionReport& o) {
    segments += o.segments;
    ambiguous += o.ambiguous;
    expected_ambiguous += o.expected_ambiguous;
    differing += o.differing;
    count_mismatches += o.count_mismatches;
    u_mismatches += o.u_mismatches;
    position_violations += o.position_violations;
    guarantee_violations += o.guarantee_violations;
    decisions += o.decisions;
    ambiguous_decisions += o.ambiguous_decisions;
    worst_position = std::max(worst_position, o.worst_position);
    worst_guarantee = std::max(worst_guarantee, o.worst_guarantee);
    worst_raw = std::max(worst_raw, o.worst_raw);
    if (first_failure.empty()) first_failure = o.first_failure;
  }
  bool passed() const {
    return count_mismatches == 0 && u_mismatches == 0 && position_violations == 0 &&
           guarantee_violations == 0;
  }
  std::string summary() const;
};

}  // namespace vks::gpu_test

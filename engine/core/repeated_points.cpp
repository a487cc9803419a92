#include "vkspline/core/repeated_points.hpp"

namespace vks {

namespace {

// Repeated-point warnings listed per curve; the rest are summarised in one more warning.
constexpr std::size_t kMaxDuplicateWarnings = 10;

std::string repeat_message(bool hermite, bool wrap, std::size_t at, std::size_t other) {
  const std::string closing = wrap ? " (the curve is closed, so they are neighbours)" : "";
  if (hermite) {
    return "position " + std::to_string(at / 2 + 1) + " (point " + std::to_string(at + 1) +
           ") repeats position " + std::to_string(other / 2 + 1) + " (point " +
           std::to_string(other + 1) + ")" + closing + ": zero-length segment there";
  }
  return "point " + std::to_string(at + 1) + " repeats point " + std::to_string(other + 1) +
         closing + ": zero tangent there";
}

}  // namespace

void warn_repeated_points(const std::vector<Vec3>& points, const CurveSpec& spec,
                          const std::string& file, const std::string& prefix,
                          const std::function<std::size_t(std::size_t)>& line_of,
                          std::vector<TrackWarning>& warnings) {
  const std::size_t n = points.size();
  const bool hermite = spec.basis == BasisType::Hermite;
  const std::size_t step = hermite ? 2 : 1;
  if (n < 2 * step) return;
  std::size_t listed = 0;
  std::size_t unlisted = 0;
  std::size_t first_unlisted_line = 0;
  // Pairs (i - step, i); a closed curve also pairs its last position with its first.
  const std::size_t last = hermite ? (n / 2 - 1) * 2 : n - 1;
  const std::size_t positions = last / step + 1;
  // With two positions the wrap pair is the same pair again.
  const std::size_t pairs = positions - 1 + (spec.closed && positions > 2 ? 1 : 0);
  for (std::size_t k = 1; k <= pairs; ++k) {
    const bool wrap = k * step > last;
    const std::size_t cur = wrap ? 0 : k * step;
    const std::size_t prev = wrap ? last : cur - step;
    if (points[cur] != points[prev]) continue;
    // The repeating point is the later one in the file; for the wrap that is the last.
    const std::size_t at = wrap ? prev : cur;
    const std::size_t other = wrap ? cur : prev;
    if (listed == kMaxDuplicateWarnings) {
      if (unlisted++ == 0) first_unlisted_line = line_of(at);
      continue;
    }
    ++listed;
    warnings.push_back({file, line_of(at), prefix + repeat_message(hermite, wrap, at, other)});
  }
  if (unlisted > 0) {
    warnings.push_back({file, first_unlisted_line,
                        prefix + std::to_string(unlisted) + " more repeated points not listed"});
  }
}

}  // namespace vks

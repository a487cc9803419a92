// Fuzzes the .sp reader (parse_sp) and the uniform Spline built from what it accepts.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vks;
  const LoadOptions options = fuzz::small_limits();
  Curve curve;
  std::vector<TrackWarning> warnings;
  try {
    curve = parse_sp(fuzz::as_text(data, size), "fuzz.sp", options, warnings);
  } catch (const Error& error) {
    fuzz::check_refusal(error, fuzz::as_text(data, size), "fuzz.sp");
    return 0;  // a refusal
  }
  fuzz::check_warnings(warnings, fuzz::as_text(data, size), "fuzz.sp");
  fuzz::check(!curve.points.empty() && curve.points.size() <= options.max_points,
              "parse_sp accepted a point count outside [1, max_points]");
  for (const Vec3& p : curve.points) {
    fuzz::check(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
                "parse_sp accepted a non-finite coordinate");
  }
  fuzz::check(curve.tag() == CurveTag::Uniform, "parse_sp made a curve that is not uniform");
  // Every basis, open and closed, on the accepted points: refusals are SplineErrors.
  for (const BasisType basis : kAllBases) {
    for (const bool closed : {false, true}) {
      try {
        const Spline spline = make_spline(curve, {.basis = basis, .closed = closed});
        // The first and last segments' geometry and Bezier form (the wrap of a closed curve).
        const std::size_t last = spline.segment_count() - 1;
        for (const std::size_t k : {std::size_t{0}, last}) {
          (void)spline.geometry(k);
          (void)spline.bezier(k);
        }
      } catch (const Error&) {
      }
    }
  }
  return 0;
}

// Fuzzes the JSON track reader (parse_json_track), then builds every curve it accepts by its
// kind and checks that to_json writes a text that loads back to the same curves.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_support.hpp"
#include "vkspline/core/catmull_rom_param.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

namespace {

using namespace vks;

void build(const Curve& curve) {
  switch (curve.tag()) {
    case CurveTag::Uniform:
      try {
        const Spline spline = make_spline(curve, curve.uniform_spec());
        (void)spline.bezier(spline.segment_count() - 1);
      } catch (const Error&) {
        // A point count the basis refuses is the builder's to report, not the reader's.
      }
      return;
    case CurveTag::Nurbs: {
      // The reader checks everything make_nurbs does: building an accepted NURBS never throws.
      const NurbsCurve nurbs = make_nurbs(curve);
      (void)nurbs.position(nurbs.t_min());
      (void)nurbs.at(0.5 * (nurbs.t_min() + nurbs.t_max()));
      fuzz::check(bezier_pieces(nurbs).size() == nurbs.span_count(),
                  "bezier_pieces disagrees with span_count");
      return;
    }
    case CurveTag::CatmullRomAlpha:
      try {
        (void)make_catmull_rom(curve);
      } catch (const Error&) {
      }
      return;
  }
  fuzz::finding("a curve of no known kind");
}

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof(Vec3)) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const LoadOptions options = fuzz::small_limits();
  Track track;
  try {
    track = parse_json_track(fuzz::as_text(data, size), "fuzz.json", options);
  } catch (const Error& error) {
    fuzz::check_refusal(error, fuzz::as_text(data, size), "fuzz.json");
    return 0;  // a refusal
  }
  fuzz::check_warnings(track.warnings, fuzz::as_text(data, size), "fuzz.json");
  fuzz::check(!track.curves.empty(), "parse_json_track accepted a track without curves");
  for (const Curve& curve : track.curves) {
    fuzz::check(!curve.points.empty() && curve.points.size() <= options.max_points,
                "parse_json_track accepted a point count outside [1, max_points]");
    build(curve);
  }
  // to_json refuses only what the loader refuses, so it writes any loaded track; the text
  // loads back to the same kinds and bit-identical points (written one per line, it may be
  // longer than the input: read it without the size limit).
  const std::string written = to_json(track);
  const Track again = parse_json_track(written, "again.json");
  fuzz::check(again.curves.size() == track.curves.size(), "to_json changed the curve count");
  for (std::size_t i = 0; i < track.curves.size(); ++i) {
    const Curve& a = track.curves[i];
    const Curve& b = again.curves[i];
    fuzz::check(a.tag() == b.tag() && a.closed() == b.closed() && a.name == b.name,
                "to_json changed a curve's kind, closed flag or name");
    fuzz::check(a.points.size() == b.points.size(), "to_json changed a point count");
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      fuzz::check(same_bits(a.points[k], b.points[k]), "to_json changed a point");
    }
  }
  return 0;
}

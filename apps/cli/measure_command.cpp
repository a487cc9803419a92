// vkspline measure TRACK: per curve its length (with the bound), its tight axis-aligned box
// (extrema from the roots of the derivative) and its control-point hull box, and its segment
// count; as text or JSON (--json). CPU: core/arc_length.hpp and core/curve_bounds.hpp in
// double; GPU: gpu::ArcLength and gpu::BoundsPass from the resident points, float32.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sample_writer.hpp"
#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/curve_bounds.hpp"
#include "vkspline/core/error.hpp"

#ifdef VKSPLINE_HAVE_GPU
#include "gpu_session.hpp"
#include "vkspline/gpu/arc_length.hpp"
#include "vkspline/gpu/curve_bounds.hpp"
#endif

namespace vks::cli {
namespace {

struct Measured {
  std::size_t segments = 0;
  double length = 0.0;
  // CPU: the proven bound on |length - true length| (truncation, plus the double sums).
  // GPU: the truncation part as the GPU computed it; float32 evaluation adds about 1e-7
  // relative on top (docs/ARC_LENGTH.md).
  double length_bound = 0.0;
  AxisBox tight = AxisBox::empty();
  AxisBox hull = AxisBox::empty();
};

Measured measure_cpu(const ReferenceCurve& curve) {
  const std::vector<BezierPiece> pieces = curve.pieces();
  Measured out;
  out.segments = pieces.size();
  const PiecesArcLength lengths(pieces, curve.closed);
  out.length = lengths.length();
  out.length_bound = lengths.bound();
  const CurveBounds bounds = curve_bounds(pieces);
  out.tight = bounds.tight;
  out.hull = bounds.hull;
  return out;
}

#ifdef VKSPLINE_HAVE_GPU
Measured measure_gpu(gpu::Context& context, gpu::ArcLength& arc, gpu::BoundsPass& boxes,
                     const ReferenceCurve& curve) {
  Measured out;
  const ResidentTrackCurve resident(context, curve);
  // A curve too long for one buffer comes in windows of whole segments (gpu_session.hpp):
  // lengths add up, boxes unite.
  for (std::size_t w = 0; w < resident.source_count(); ++w) {
    const gpu::CurveSource& source = resident.source(w);
    out.segments += source.segment_count();
    const gpu::ArcLengths lengths = arc.measure(source);
    out.length += lengths.length();
    out.length_bound += lengths.truncation_bound();
    const CurveBounds bounds = boxes.bounds(source);  // world coordinates
    out.tight.unite(bounds.tight);
    out.hull.unite(bounds.hull);
  }
  return out;
}
#endif

void put(std::string& s, double v) {
  char text[32];
  s.append(text, std::to_chars(text, text + sizeof text, v).ptr);
}

void put_vec(std::string& s, const Vec3& v) {
  s += "[";
  for (int a = 0; a < 3; ++a) {
    if (a > 0) s += ", ";
    put(s, v[a]);
  }
  s += "]";
}

// A JSON string: the curve names come from the track file.
void put_string(std::string& s, const std::string& text) {
  s += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      s += escaped;
    } else {
      s += c;
    }
  }
  s += '"';
}

void put_box_json(std::string& s, const AxisBox& box) {
  s += "{\"min\": ";
  put_vec(s, box.lo);
  s += ", \"max\": ";
  put_vec(s, box.hi);
  s += "}";
}

std::string as_json(const MeasureOptions& options, const std::vector<ReferenceCurve>& curves,
                    const std::vector<Measured>& measured) {
  std::string s = "{\n  \"track\": ";
  put_string(s, options.curve.track);
  s += ",\n  \"backend\": ";
  put_string(s, options.backend);
  s += ",\n  \"curves\": [";
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Measured& m = measured[c];
    s += c == 0 ? "\n" : ",\n";
    s += "    {\"curve\": " + std::to_string(c) + ", \"name\": ";
    put_string(s, curves[c].name);
    s += ", \"kind\": ";
    put_string(s, curves[c].description);
    s += ", \"closed\": ";
    s += curves[c].closed ? "true" : "false";
    s += ", \"segments\": " + std::to_string(m.segments) + ",\n     \"length\": ";
    put(s, m.length);
    s += options.backend == "gpu" ? ", \"length_truncation_bound\": " : ", \"length_bound\": ";
    put(s, m.length_bound);
    s += ",\n     \"tight_box\": ";
    put_box_json(s, m.tight);
    s += ",\n     \"hull_box\": ";
    put_box_json(s, m.hull);
    s += "}";
  }
  s += "\n  ]\n}\n";
  return s;
}

std::string as_text(const MeasureOptions& options, const std::vector<ReferenceCurve>& curves,
                    const std::vector<Measured>& measured) {
  std::string s;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Measured& m = measured[c];
    s += "curve " + std::to_string(c) + " '" + curves[c].name + "' (" + curves[c].description +
         "): " + std::to_string(m.segments) + " segments\n  length     ";
    put(s, m.length);
    s += options.backend == "gpu" ? "  (truncation bound " : "  (bound ";
    char bound[32];
    std::snprintf(bound, sizeof bound, "%.2g", m.length_bound);
    s += bound;
    s += options.backend == "gpu" ? "; float32 adds ~1e-7 relative)\n" : ")\n";
    s += "  tight box  ";
    put_vec(s, m.tight.lo);
    s += " .. ";
    put_vec(s, m.tight.hi);
    s += "\n  hull box   ";
    put_vec(s, m.hull.lo);
    s += " .. ";
    put_vec(s, m.hull.hi);
    s += "\n";
  }
  return s;
}

}  // namespace

int run_measure(const MeasureOptions& options) {
  const bool gpu = gpu_backend(options.backend);
  const LoadedReferenceTrack loaded = load_reference_curves(options.curve);
  std::vector<Measured> measured;
#ifdef VKSPLINE_HAVE_GPU
  if (gpu) {
    const auto context = open_context(options.device, options.validation);
    gpu::ArcLength arc(*context);
    gpu::BoundsPass boxes(*context);
    for (const ReferenceCurve& curve : loaded.curves) {
      measured.push_back(measure_gpu(*context, arc, boxes, curve));
    }
    check_validation(*context);
  }
#endif
  if (!gpu) {
    for (const ReferenceCurve& curve : loaded.curves) measured.push_back(measure_cpu(curve));
  }
  const std::string text = options.json ? as_json(options, loaded.curves, measured)
                                        : as_text(options, loaded.curves, measured);
  // A file appears complete or not at all (BufferedOutput writes it atomically).
  BufferedOutput out(options.out, false);
  out.put(text.data(), text.size());
  out.finish();
  return 0;
}

}  // namespace vks::cli

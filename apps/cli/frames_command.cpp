// vkspline frames TRACK --spacing D: the frame of every curve at even arc-length spacing D
// (core/arc_length.hpp's rule: s = i D, and the end of an open curve), rotation-minimizing or
// Frenet, with curvature and torsion: CSV rows
// curve,s,x,y,z,tx,ty,tz,nx,ny,nz,bx,by,bz,curvature,torsion. CPU: PiecesArcLength,
// even_spacing and curve_frames in double; GPU: gpu::ArcLength's even spacing feeding
// gpu::Framer's parallel scan on the device, nothing read back between them.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sample_writer.hpp"
#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/curve_frames.hpp"
#include "vkspline/core/error.hpp"

#ifdef VKSPLINE_HAVE_GPU
#include "gpu_session.hpp"
#include "vkspline/gpu/arc_length.hpp"
#include "vkspline/gpu/frames.hpp"
#include "vkspline/gpu/resident_pieces.hpp"
#endif

namespace vks::cli {
namespace {

CurveFrameOptions frame_options(const FramesOptions& options) {
  CurveFrameOptions out;
  if (options.method == "rmf") {
    out.method = CurveFrameMethod::RotationMinimizing;
  } else if (options.method == "frenet") {
    out.method = CurveFrameMethod::Frenet;
  } else {
    throw_bad_input("unknown method '" + options.method + "'; expected rmf or frenet");
  }
  return out;
}

class FrameRows {
 public:
  explicit FrameRows(const std::string& path) : out_(path, false) {
    const char* header = "curve,s,x,y,z,tx,ty,tz,nx,ny,nz,bx,by,bz,curvature,torsion\n";
    out_.put(header, std::char_traits<char>::length(header));
  }
  void row(std::size_t curve, double s, const Vec3& x, const Vec3& t, const Vec3& n, const Vec3& b,
           double curvature, double torsion) {
    line_ = std::to_string(curve);
    put(s);
    for (const Vec3* v : {&x, &t, &n, &b}) {
      for (int a = 0; a < 3; ++a) put((*v)[a]);
    }
    put(curvature);
    put(torsion);
    line_ += '\n';
    out_.put(line_.data(), line_.size());
    ++rows_;
  }
  // GPU values: printed as the float32 they are (shortest digits), the position as origin +
  // position in double where the origin is not zero.
  void row(std::size_t curve, double s, const Vec3& origin, const float x[3], const float t[3],
           const float n[3], const float b[3], float curvature, float torsion) {
    line_ = std::to_string(curve);
    put(s);
    for (int a = 0; a < 3; ++a) {
      if (origin == Vec3(0.0)) {
        put_float(x[a]);
      } else {
        put(origin[a] + static_cast<double>(x[a]));
      }
    }
    for (const float* v : {t, n, b}) {
      for (int a = 0; a < 3; ++a) put_float(v[a]);
    }
    put_float(curvature);
    put_float(torsion);
    line_ += '\n';
    out_.put(line_.data(), line_.size());
    ++rows_;
  }
  void finish() { out_.finish(); }
  std::uint64_t rows() const { return rows_; }

 private:
  void put(double v) {
    char text[32];
    line_ += ',';
    line_.append(text, std::to_chars(text, text + sizeof text, v).ptr);
  }
  void put_float(float v) {
    char text[32];
    line_ += ',';
    line_.append(text, std::to_chars(text, text + sizeof text, v).ptr);
  }
  BufferedOutput out_;
  std::string line_;
  std::uint64_t rows_ = 0;
};

void frames_cpu(const std::vector<ReferenceCurve>& curves, const FramesOptions& options,
                FrameRows& rows) {
  const CurveFrameOptions frame = frame_options(options);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::vector<BezierPiece> pieces = curves[c].pieces();
    const PiecesArcLength lengths(pieces, curves[c].closed);
    const EvenSpacing spacing = even_spacing(lengths, options.spacing);
    std::vector<FrameParameter> samples;
    samples.reserve(spacing.points.size());
    for (const SpacedPoint& p : spacing.points) {
      samples.push_back({static_cast<std::uint32_t>(p.piece), p.u, p.s});
    }
    const CurveFrames frames =
        curve_frames(pieces, curves[c].closed, samples, lengths.length(), frame);
    for (const FrameSample& f : frames.samples) {
      rows.row(c, f.s, f.position, f.tangent, f.normal, f.binormal, f.curvature, f.torsion);
    }
  }
}

#ifdef VKSPLINE_HAVE_GPU
// The same frames on the GPU: per curve the arc-length table (gpu::ArcLength::measure), the
// even spacing from it (space), and the frames at those points (gpu::Framer), all on the
// device from the resident points; only the frames are read back.
void frames_gpu(const std::vector<ReferenceCurve>& curves, const FramesOptions& options,
                FrameRows& rows) {
  const CurveFrameOptions frame = frame_options(options);
  const auto context = open_context(options.device, options.validation);
  gpu::ArcLength arc(*context);
  gpu::Framer framer(*context);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const ResidentTrackCurve resident(*context, curves[c]);
    if (resident.source_count() != 1) {
      throw_limit("curve '" + curves[c].name +
                  "' has more control points than one GPU buffer holds; its frames are carried "
                  "along the whole curve: use --backend cpu");
    }
    const gpu::CurveSource& source = resident.source(0);
    // A uniform cubic becomes pieces once, for both passes.
    std::optional<gpu::ResidentPieces> bezier;
    if (!source.is_pieces()) bezier.emplace(gpu::ResidentPieces::bezier(source));
    const gpu::CurveSource pieces = bezier ? gpu::CurveSource(*bezier) : source;
    const gpu::ArcLengths lengths = arc.measure(pieces);
    const gpu::SpacedPoints points = arc.space(lengths, options.spacing);
    const gpu::FrameBuffer frames =
        framer.frames(pieces, points.buffer(), points.count(), lengths.length(), frame);
    // Frame i is at point i, numbered in order along the curve: s = i D in double, and the
    // end of an open curve (the last point) is the length itself. Only the frames come back.
    const std::vector<gpu::GpuFrame> out = frames.read();
    for (std::size_t i = 0; i < points.count(); ++i) {
      const double s = std::min(static_cast<double>(i) * options.spacing, lengths.length());
      const gpu::GpuFrame& f = out[i];
      rows.row(c, s, frames.origin(), f.position, f.tangent, f.normal, f.binormal, f.curvature,
               f.torsion);
    }
  }
  check_validation(*context);
}
#endif

}  // namespace

int run_frames(const FramesOptions& options) {
  // Unused where the GPU backend is not built: gpu_backend() has refused gpu there.
  [[maybe_unused]] const bool gpu = gpu_backend(options.backend);
  if (!(options.spacing > 0.0) || !std::isfinite(options.spacing)) {
    throw_bad_input("--spacing must be finite and > 0");
  }
  frame_options(options);  // a bad --method is refused before anything is read or written
  const LoadedReferenceTrack loaded = load_reference_curves(options.curve);
  FrameRows rows(options.out);
#ifdef VKSPLINE_HAVE_GPU
  if (gpu) {
    frames_gpu(loaded.curves, options, rows);
  } else {
    frames_cpu(loaded.curves, options, rows);
  }
#else
  frames_cpu(loaded.curves, options, rows);
#endif
  rows.finish();
  std::fprintf(stderr, "%s: %llu frames, %zu curve(s) (%s, spacing %g, backend %s)\n",
               options.curve.track.c_str(), static_cast<unsigned long long>(rows.rows()),
               loaded.curves.size(), options.method.c_str(), options.spacing,
               options.backend.c_str());
  return 0;
}

}  // namespace vks::cli

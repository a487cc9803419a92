// vkspline resample: points evenly spaced by arc length (core/arc_length.hpp's rule), CSV
// curve,segment,u,s,x,y,z, from the double reference (cpu) or gpu::ArcLength::space (gpu).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <string>

#include "commands.hpp"
#include "sample_writer.hpp"
#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/error.hpp"

#ifdef VKSPLINE_HAVE_GPU
#include "gpu_session.hpp"
#include "vkspline/gpu/arc_length.hpp"
#endif

namespace vks::cli {
namespace {

// Rows curve,segment,u,s,x,y,z, each number the shortest decimal that reads back to it.
class SpacedWriter {
 public:
  explicit SpacedWriter(const std::string& path) : out_(path, false) {
    static constexpr char kHeader[] = "curve,segment,u,s,x,y,z\n";
    out_.put(kHeader, sizeof(kHeader) - 1);
  }
  template <typename T>
  void row(std::size_t curve, std::size_t segment, double u, double s, const T (&p)[3]) {
    char line[256];
    char* const end = line + sizeof(line) - 1;
    char* at = std::to_chars(line, end, curve).ptr;
    auto field = [&](auto value) {
      *at++ = ',';
      at = std::to_chars(at, end, value).ptr;
    };
    field(segment);
    field(u);
    field(s);
    for (T value : p) field(value);
    *at++ = '\n';
    out_.put(line, static_cast<std::size_t>(at - line));
    ++rows_;
  }
  void finish() { out_.finish(); }
  std::uint64_t rows() const { return rows_; }

 private:
  BufferedOutput out_;
  std::uint64_t rows_ = 0;
};

using Output = LazyOutput<SpacedWriter>;

void resample_cpu(const std::vector<ReferenceCurve>& curves, double spacing, Output& out) {
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::vector<BezierPiece> pieces = curves[c].pieces();
    const PiecesArcLength table(pieces, curves[c].closed);
    const EvenSpacing spaced = even_spacing(table, spacing);
    for (const SpacedPoint& p : spaced.points) {
      const double position[3] = {p.position.x, p.position.y, p.position.z};
      out.get().row(c, p.piece, p.u, p.s, position);
    }
  }
}

#ifdef VKSPLINE_HAVE_GPU
// The double whose shortest decimal is the float's (a GPU u prints as float32 digits).
double shortest(float value) {
  char text[32];
  const char* end = std::to_chars(text, text + sizeof(text), value).ptr;
  double out = value;
  std::from_chars(text, end, out);
  return out;
}

void resample_gpu(const std::vector<ReferenceCurve>& curves, const ResampleOptions& options,
                  Output& out) {
  const auto context = open_context(options.device, options.validation);
  const gpu::ArcLength arc(*context);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const ResidentTrackCurve resident(*context, curves[c]);
    if (resident.source_count() != 1) {
      throw_limit("curve '" + curves[c].name +
                  "' is too long for one GPU buffer, and arc length does not run across "
                  "windows: use --backend cpu");
    }
    const gpu::SpacedPoints spaced = arc.space(resident.source(0), options.spacing);
    const Vec3 origin = spaced.origin();
    for (const gpu::GpuSpacedPoint& p : spaced.read()) {
      // s: i D in double (the end of an open curve: the GPU's length), as the reference.
      const bool end = !spaced.closed() && p.index + 1 == spaced.count();
      const double s = end ? spaced.length() : static_cast<double>(p.index) * options.spacing;
      if (origin == Vec3(0.0)) {
        const float position[3] = {p.position[0], p.position[1], p.position[2]};
        out.get().row(c, p.segment, shortest(p.u), s, position);
      } else {
        const double position[3] = {origin.x + p.position[0], origin.y + p.position[1],
                                    origin.z + p.position[2]};
        out.get().row(c, p.segment, shortest(p.u), s, position);
      }
    }
  }
  check_validation(*context);
}
#endif

}  // namespace

int run_resample(const ResampleOptions& options) {
  if (!(options.spacing > 0.0) || !std::isfinite(options.spacing)) {
    throw_bad_input("--spacing must be a finite length > 0, got " +
                    std::to_string(options.spacing));
  }
  // Unused where the GPU backend is not built: gpu_backend() has refused gpu there.
  [[maybe_unused]] const bool gpu = gpu_backend(options.backend);
  const LoadedReferenceTrack loaded = load_reference_curves(options.curve);
  Output out(options.out);
  try {
#ifdef VKSPLINE_HAVE_GPU
    if (gpu)
      resample_gpu(loaded.curves, options, out);
    else
      resample_cpu(loaded.curves, options.spacing, out);
#else
    resample_cpu(loaded.curves, options.spacing, out);
#endif
    out.finish();
  } catch (...) {
    out.discard();
    throw;
  }
  std::fprintf(stderr, "%s: %zu curve(s), %llu points at spacing %g (backend %s)%s%s\n",
               options.curve.track.c_str(), loaded.curves.size(),
               static_cast<unsigned long long>(out.rows()), options.spacing,
               options.backend.c_str(), out.to_stdout() ? "" : " written to ",
               out.to_stdout() ? "" : options.out.c_str());
  return 0;
}

}  // namespace vks::cli

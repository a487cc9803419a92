#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "commands.hpp"
#include "vkspline/core/error.hpp"
#ifdef VKSPLINE_HAVE_GPU
#include "gpu_session.hpp"
#include "vkspline/gpu/evaluator.hpp"
#endif
#include "sample_writer.hpp"
#include "svg_plot.hpp"
#include "vkspline/core/reference.hpp"

namespace vks::cli {
namespace {

// Rows of one curve: N per segment, plus the end point u = 1 of an open curve.
std::uint64_t row_count(std::size_t segments, bool closed, std::size_t per_segment) {
  return static_cast<std::uint64_t>(segments) * per_segment + (closed ? 0 : 1);
}

// Progress on stderr for long runs, only when stderr is a terminal, at most every 0.5 s.
class Progress {
 public:
  explicit Progress(std::uint64_t total)
      : total_(total), enabled_(total > 2'000'000 && isatty(STDERR_FILENO) != 0) {}
  void update(std::uint64_t done) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    std::fprintf(stderr, "\rsampling: %3.0f%%",
                 100.0 * static_cast<double>(done) / static_cast<double>(total_));
  }
  void done() {
    if (enabled_) std::fprintf(stderr, "\rsampling: 100%%\n");
  }

 private:
  std::uint64_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

SampleFormat parse_format(const std::string& name) {
  if (name == "csv") return SampleFormat::Csv;
  if (name == "bin") return SampleFormat::Bin;
  throw_bad_input("unknown format '" + name + "'; expected csv or bin");
}

void sample_cpu(const std::vector<ReferenceCurve>& curves, std::size_t per_segment,
                SampleWriter& writer, Progress& progress) {
  const double n = static_cast<double>(per_segment);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const ReferenceCurve& curve = curves[c];
    for (std::size_t k = 0; k < curve.segment_count(); ++k) {
      for (std::size_t j = 0; j < per_segment; ++j) {
        const double u = static_cast<double>(j) / n;
        const CurvePoint point = curve.at(k, u);
        writer.row(c, k, u, point.position, point.d1);
      }
      progress.update(writer.rows());
    }
    if (!curve.closed) {
      const std::size_t last = curve.segment_count() - 1;
      const CurvePoint point = curve.at(last, 1.0);
      writer.row(c, last, 1.0, point.position, point.d1);
    }
  }
}

#ifdef VKSPLINE_HAVE_GPU
// The same rows from the GPU evaluator: each curve's data go to the device once, the rows
// stream back chunk by chunk, in the CPU's order, as float32. NURBS and parameterized
// Catmull-Rom curves are evaluated as pieces (gpu::ResidentPieces), derived on the GPU.
void sample_gpu(gpu::Context& context, const std::vector<ReferenceCurve>& curves,
                const SampleOptions& options, SampleWriter& writer, Progress& progress) {
  gpu::Evaluator evaluator(context);
  const auto per_segment = static_cast<std::uint32_t>(options.per_segment);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const ReferenceCurve& curve = curves[c];
    const ResidentTrackCurve resident(context, curve);
    // A curve too long for one buffer comes in windows of segments (gpu_session.hpp).
    for (std::size_t w = 0; w < resident.source_count(); ++w) {
      const gpu::CurveSource& source = resident.source(w);
      const gpu::SampleGrid grid{source.segment_count(), per_segment, source.closed()};
      const std::size_t first_segment = resident.first_segment(w);
      // The window's final row (u = 1) is the curve's only if it ends the open curve.
      const std::uint64_t rows_kept = grid.row_count() - (resident.keeps_end(w) ? 0 : 1);
      // The rows are relative to the curve's origin: added back in double (at the world
      // origin nothing is added, and the rows print as the float32 values they are).
      const Vec3 origin = source.origin();
      evaluator.sample(source, per_segment,
                       [&](std::span<const gpu::GpuSample> rows, std::uint64_t first) {
                         for (std::size_t i = 0; i < rows.size(); ++i) {
                           const std::uint64_t row = first + i;
                           if (row >= rows_kept) break;
                           writer.row(c, first_segment + grid.segment_of(row), grid.u_of(row),
                                      origin, rows[i].position, rows[i].derivative);
                         }
                         progress.update(writer.rows());
                       });
    }
  }
  check_validation(context);
}
#endif

void write_picture(const std::vector<ReferenceCurve>& curves, const std::string& path,
                   const std::string& title) {
  std::vector<PlotCurve> plots;
  for (const ReferenceCurve& curve : curves) {
    PlotCurve plot;
    plot.label = curve.name + " (" + curve.description + ", " +
                 std::to_string(curve.segment_count()) + " segments)";
    plot.control_points = curve.control_points;
    // Enough points that the picture is smooth, few enough that it stays small.
    const std::size_t per_segment =
        std::clamp<std::size_t>(20000 / std::max<std::size_t>(curve.segment_count(), 1), 2, 32);
    for (std::size_t k = 0; k < curve.segment_count(); ++k) {
      for (std::size_t j = 0; j < per_segment; ++j) {
        plot.samples.push_back(
            curve.at(k, static_cast<double>(j) / static_cast<double>(per_segment)).position);
      }
    }
    plot.samples.push_back(curve.at(curve.segment_count() - 1, 1.0).position);
    plots.push_back(std::move(plot));
  }
  write_svg(path, title, plots);
}

}  // namespace

int run_sample(const SampleOptions& options) {
  if (options.per_segment == 0) throw_bad_input("--per-segment must be at least 1");
  if (options.per_segment > (std::size_t{1} << 24)) {
    throw_bad_input("--per-segment must be at most 16777216 (2^24)");
  }
  const SampleFormat format = parse_format(options.format);
  const bool gpu = gpu_backend(options.backend);
  if (format == SampleFormat::Bin && (options.out.empty() || options.out == "-") &&
      isatty(STDOUT_FILENO)) {
    throw_bad_input("--format bin writes binary: give --out FILE");
  }
  // Everything is loaded and checked before the output file is created, so a bad track
  // leaves no half-written file behind.
  const LoadedReferenceTrack reference = load_reference_curves(options.curve);
  std::uint64_t total = 0;
  for (const ReferenceCurve& curve : reference.curves) {
    total += row_count(curve.segment_count(), curve.closed, options.per_segment);
  }
  Progress progress(total);
  if (gpu) {
#ifdef VKSPLINE_HAVE_GPU
    // The device too: without one (or without the Vulkan loader) no file is created.
    const auto context = open_context(options.device, options.validation);
    SampleWriter writer(options.out, format);
    sample_gpu(*context, reference.curves, options, writer, progress);
    writer.finish();
#endif
  } else {
    SampleWriter writer(options.out, format);
    sample_cpu(reference.curves, options.per_segment, writer, progress);
    writer.finish();
  }
  progress.done();

  const bool to_stdout = options.out.empty() || options.out == "-";
  std::fprintf(stderr, "%s: %zu curve(s), %llu rows (%zu per segment, backend %s)%s%s\n",
               options.curve.track.c_str(), reference.curves.size(),
               static_cast<unsigned long long>(total), options.per_segment, options.backend.c_str(),
               to_stdout ? "" : " written to ", to_stdout ? "" : options.out.c_str());
  if (!options.svg.empty()) {
    const std::string title =
        reference.track.name.empty() ? options.curve.track : reference.track.name;
    write_picture(reference.curves, options.svg, title);
    std::fprintf(stderr, "picture of the curve and its control points written to %s\n",
                 options.svg.c_str());
  }
  return 0;
}

}  // namespace vks::cli

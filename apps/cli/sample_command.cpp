#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "commands.hpp"
#include "core/reference.hpp"
#include "sample_writer.hpp"
#include "svg_plot.hpp"

namespace vks::cli {
namespace {

// Rows of one curve: N per segment, plus the end point u = 1 of an open curve.
std::uint64_t row_count(const Spline& spline, std::size_t per_segment) {
  return static_cast<std::uint64_t>(spline.segment_count()) * per_segment +
         (spline.spec().closed ? 0 : 1);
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
    std::fprintf(stderr, "\rsampling: %3.0f%%", 100.0 * static_cast<double>(done) /
                                                     static_cast<double>(total_));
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
  throw std::invalid_argument("unknown format '" + name + "'; expected csv or bin");
}

void sample_cpu(const LoadedTrack& loaded, std::size_t per_segment, SampleWriter& writer,
                Progress& progress) {
  const double n = static_cast<double>(per_segment);
  for (std::size_t c = 0; c < loaded.curves.size(); ++c) {
    const Spline& spline = loaded.curves[c].spline;
    const ReferenceEvaluator ref(spline);
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      for (std::size_t j = 0; j < per_segment; ++j) {
        const double u = static_cast<double>(j) / n;
        const CurvePoint point = ref.at(k, u);
        writer.row(c, k, u, point.position, point.d1);
      }
      progress.update(writer.rows());
    }
    if (!spline.spec().closed) {
      const std::size_t last = ref.segment_count() - 1;
      const CurvePoint point = ref.at(last, 1.0);
      writer.row(c, last, 1.0, point.position, point.d1);
    }
  }
}

void write_picture(const LoadedTrack& loaded, const std::string& path, const std::string& title) {
  std::vector<PlotCurve> plots;
  for (const LoadedCurve& loaded_curve : loaded.curves) {
    const Spline& spline = loaded_curve.spline;
    const ReferenceEvaluator ref(spline);
    PlotCurve plot;
    plot.label = loaded_curve.curve->name + " (" + std::string(basis_name(spline.spec().basis)) +
                 (spline.spec().closed ? ", closed" : ", open") + ", " +
                 std::to_string(spline.segment_count()) + " segments)";
    plot.control_points.assign(spline.points().begin(), spline.points().end());
    // Enough points that the picture is smooth, few enough that it stays small.
    const std::size_t per_segment =
        std::clamp<std::size_t>(20000 / std::max<std::size_t>(spline.segment_count(), 1), 2, 32);
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      for (std::size_t j = 0; j < per_segment; ++j) {
        plot.samples.push_back(
            ref.at(k, static_cast<double>(j) / static_cast<double>(per_segment)).position);
      }
    }
    plot.samples.push_back(ref.at(ref.segment_count() - 1, 1.0).position);
    plots.push_back(std::move(plot));
  }
  write_svg(path, title, plots);
}

}  // namespace

int run_sample(const SampleOptions& options) {
  if (options.per_segment == 0) throw std::invalid_argument("--per-segment must be at least 1");
  const SampleFormat format = parse_format(options.format);
  if (options.backend != "cpu") {
    throw std::invalid_argument("unknown backend '" + options.backend + "'; expected cpu");
  }
  if (format == SampleFormat::Bin && (options.out.empty() || options.out == "-") &&
      isatty(STDOUT_FILENO)) {
    throw std::invalid_argument("--format bin writes binary: give --out FILE");
  }
  const LoadedTrack loaded = load_curves(options.curve);

  std::uint64_t total = 0;
  for (const LoadedCurve& curve : loaded.curves) total += row_count(curve.spline, options.per_segment);
  Progress progress(total);
  SampleWriter writer(options.out, format);
  sample_cpu(loaded, options.per_segment, writer, progress);
  writer.finish();
  progress.done();

  const bool to_stdout = options.out.empty() || options.out == "-";
  std::fprintf(stderr, "%s: %zu curve(s), %llu rows (%zu per segment, backend %s)%s%s\n",
               options.curve.track.c_str(), loaded.curves.size(),
               static_cast<unsigned long long>(writer.rows()), options.per_segment,
               options.backend.c_str(), to_stdout ? "" : " written to ",
               to_stdout ? "" : options.out.c_str());
  if (!options.svg.empty()) {
    const std::string title = (loaded.track.name.empty() ? options.curve.track : loaded.track.name);
    write_picture(loaded, options.svg, title);
    std::fprintf(stderr, "picture of the curve and its control points written to %s\n",
                 options.svg.c_str());
  }
  return 0;
}

}  // namespace vks::cli

#include <cstdio>
#include <stdexcept>

#include "commands.hpp"
#include "core/reference.hpp"
#include "core/subdivision.hpp"
#include "sample_writer.hpp"

namespace vks::cli {
namespace {

SubdivisionOptions subdivision_options(const TessellateOptions& options) {
  const int modes = (options.max_length ? 1 : 0) + (options.tolerance ? 1 : 0) +
                    (options.recursive ? 1 : 0);
  if (modes != 1) {
    throw std::invalid_argument("give exactly one of --max-length L, --tolerance T, --recursive L");
  }
  SubdivisionOptions out;
  if (options.max_length) {
    out.mode = SubdivisionMode::MaxLength;
    out.length = *options.max_length;
  } else if (options.tolerance) {
    out.mode = SubdivisionMode::Flatness;
    out.tolerance = *options.tolerance;
  } else {
    out.mode = SubdivisionMode::Recursive;
    out.length = *options.recursive;
  }
  out.max_depth = options.max_depth;
  return out;
}

}  // namespace

int run_tessellate(const TessellateOptions& options) {
  const SubdivisionOptions subdivision = subdivision_options(options);
  if (options.backend != "cpu") {
    throw std::invalid_argument("unknown backend '" + options.backend + "'; expected cpu");
  }
  const LoadedTrack loaded = load_curves(options.curve);
  VertexWriter writer(options.out);
  std::size_t at_limit = 0;
  for (std::size_t c = 0; c < loaded.curves.size(); ++c) {
    const Spline& spline = loaded.curves[c].spline;
    const ReferenceEvaluator ref(spline);
    const Subdivision result = subdivide(ref, spline.spec().closed, subdivision);
    at_limit += result.segments_at_depth_limit;
    for (const SubdivisionVertex& v : result.vertices) writer.row(c, v.segment, v.u, v.position);
  }
  writer.finish();
  const bool to_stdout = options.out.empty() || options.out == "-";
  std::fprintf(stderr, "%s: %zu curve(s), %llu vertices (backend %s)%s%s\n",
               options.curve.track.c_str(), loaded.curves.size(),
               static_cast<unsigned long long>(writer.rows()), options.backend.c_str(),
               to_stdout ? "" : " written to ", to_stdout ? "" : options.out.c_str());
  if (at_limit > 0) {
    std::fprintf(stderr,
                 "warning: the depth limit %u stopped the recursion in %zu segment(s): their "
                 "lines may be longer than asked (raise --max-depth)\n",
                 subdivision.max_depth, at_limit);
  }
  return 0;
}

}  // namespace vks::cli

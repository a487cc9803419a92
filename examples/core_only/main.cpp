// core_only: the CPU side of vkspline without Vulkan (link vkspline::core only): load a track,
// build each uniform cubic curve, evaluate the double-precision reference, adaptively
// subdivide it, and write the track back as JSON.
//   core_only TRACK [SAMPLES_PER_SEGMENT] [OUT.json]
#include <charconv>
#include <cstdio>
#include <fstream>
#include <string>
#include <vkspline/core.hpp>

void field(double value) {  // ",value", shortest round-trip decimal
  char text[40] = ",";
  std::fwrite(text, 1, std::to_chars(text + 1, text + sizeof(text), value).ptr - text, stdout);
}

int main(int argc, char** argv) try {
  if (argc < 2) return std::fprintf(stderr, "usage: core_only TRACK [N] [OUT.json]\n"), 2;
  const std::size_t n = argc > 2 ? std::stoul(argv[2]) : 16;
  const vks::Track track = vks::load_track(argv[1]);
  std::printf("curve,segment,u,x,y,z,dx,dy,dz\n");
  for (std::size_t c = 0; c < track.curves.size(); ++c) {
    const auto* cubic = track.curves[c].as<vks::UniformCubic>();  // NURBS: vks::make_nurbs
    if (cubic == nullptr) continue;
    const vks::Spline spline = vks::make_spline(track.curves[c], cubic->spec);
    const vks::ReferenceEvaluator reference(spline);
    auto row = [&](std::size_t k, double u) {
      const vks::CurvePoint p = reference.at(k, u);
      std::printf("%zu,%zu", c, k);
      field(u);
      for (int i = 0; i < 3; ++i) field(p.position[i]);
      for (int i = 0; i < 3; ++i) field(p.d1[i]);
      std::putchar('\n');
    };
    for (std::size_t k = 0; k < reference.segment_count(); ++k) {
      for (std::size_t j = 0; j < n; ++j) row(k, static_cast<double>(j) / static_cast<double>(n));
    }
    if (!cubic->spec.closed) row(reference.segment_count() - 1, 1.0);
    // The adaptive polyline: segments no longer than 0.05 (core/subdivision.hpp).
    vks::SubdivisionOptions adaptive;
    adaptive.mode = vks::SubdivisionMode::MaxLength;
    adaptive.length = 0.05;
    std::fprintf(stderr, "curve %zu (%s): %zu segments, %zu vertices at max length 0.05\n", c,
                 track.curves[c].name.c_str(), reference.segment_count(),
                 vks::subdivide(reference, cubic->spec.closed, adaptive).vertices.size());
  }
  if (argc > 3) std::ofstream(argv[3]) << vks::to_json(track);
} catch (const vks::Error& error) {
  std::fprintf(stderr, "core_only: %s\n", error.what());
  return vks::exit_status(error.code());  // 2: bad input or a limit, 1: the rest
}

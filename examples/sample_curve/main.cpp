// sample_curve: load a track, evaluate its uniform cubic curves on the GPU, print the rows as
// CSV (the columns and numbers of `vkspline sample --backend gpu`).
//   sample_curve TRACK [SAMPLES_PER_SEGMENT]
#include <charconv>
#include <cstdio>
#include <string>
#include <vkspline/vkspline.hpp>

template <typename Number>
void field(Number value) {  // ",value", shortest round-trip decimal
  char text[40] = ",";
  std::fwrite(text, 1, std::to_chars(text + 1, text + sizeof(text), value).ptr - text, stdout);
}

int main(int argc, char** argv) try {
  if (argc < 2) return std::fprintf(stderr, "usage: sample_curve TRACK [N]\n"), 2;
  const std::uint32_t n = argc > 2 ? static_cast<std::uint32_t>(std::stoul(argv[2])) : 16;
  const vks::Track track = vks::load_track(argv[1]);
  vks::gpu::Context context;  // the first discrete GPU, else integrated, else any (lavapipe)
  vks::gpu::Evaluator evaluator(context);
  std::printf("curve,segment,u,x,y,z,dx,dy,dz\n");
  for (std::size_t c = 0; c < track.curves.size(); ++c) {
    const auto* cubic = track.curves[c].as<vks::UniformCubic>();  // NURBS: gpu::ResidentPieces
    if (cubic == nullptr) continue;
    // Uploaded once, relative to the curve's own origin (0 near the world origin).
    const vks::gpu::ResidentCurve points(context, track.curves[c].points,
                                         {.roles = vks::point_roles(cubic->spec.basis)});
    const vks::gpu::CurveSource source(points, cubic->spec);
    const vks::gpu::SampleGrid grid{source.segment_count(), n, cubic->spec.closed};
    evaluator.sample(source, n, [&](auto rows, std::uint64_t row) {
      for (const vks::gpu::GpuSample& s : rows) {
        std::printf("%zu,%llu", c, static_cast<unsigned long long>(grid.segment_of(row)));
        field(grid.u_of(row++));
        const vks::Vec3 p = vks::gpu::world_position(s, source.origin());  // in double
        for (int i = 0; i < 3; ++i) field(p[i]);
        for (float v : s.derivative) field(v);
        std::putchar('\n');
      }
    });
  }
} catch (const vks::Error& error) {
  std::fprintf(stderr, "sample_curve: %s\n", error.what());
  return vks::exit_status(error.code());  // 2: bad input or a limit, 1: the rest
}

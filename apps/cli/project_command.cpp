// vkspline project TRACK --points FILE: the nearest point of the track's curves to each query
// point (core/closest_point.hpp on the CPU, gpu::ClosestPoints on the GPU), as CSV rows
// query,curve,segment,u,x,y,z,distance in the queries' order, world coordinates (the issue's
// columns); --certified adds a ninth, the search's bound: distance - certified <= the true
// minimum over the backend's curve (the tolerance on the CPU; on the GPU the tolerance or
// more, docs/CLOSEST_POINT.md). stderr says how many queries ended above the tolerance and
// the largest certificate.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <glm/geometric.hpp>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sample_writer.hpp"
#include "vkspline/core/closest_point.hpp"
#include "vkspline/core/error.hpp"

#ifdef VKSPLINE_HAVE_GPU
#include "gpu_session.hpp"
#include "vkspline/gpu/closest_points.hpp"
#endif

namespace vks::cli {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_number(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// The query points: CSV with the header x,y,z, then one point a line (blank lines skipped).
std::vector<Vec3> read_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_bad_input("cannot open the points file '" + path + "'");
  std::string line;
  std::size_t number = 0;
  bool header = false;
  std::vector<Vec3> points;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(trim(field));
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (!header) {
      if (fields != std::vector<std::string>{"x", "y", "z"}) {
        throw_bad_input(path + ":" + std::to_string(number) +
                        ": expected the header 'x,y,z', got '" + trim(line) + "'");
      }
      header = true;
      continue;
    }
    Vec3 p;
    if (fields.size() != 3 || !parse_number(fields[0], p.x) || !parse_number(fields[1], p.y) ||
        !parse_number(fields[2], p.z)) {
      throw_bad_input(path + ":" + std::to_string(number) +
                      ": expected three finite numbers x,y,z, got '" + trim(line) + "'");
    }
    points.push_back(p);
  }
  if (!header) throw_bad_input(path + ": empty; expected the header 'x,y,z' and points");
  return points;
}

struct Nearest {
  std::size_t curve = 0;
  std::size_t segment = 0;
  double u = 0.0;
  Vec3 point{0.0};
  double distance = std::numeric_limits<double>::infinity();
  double certified = 0.0;
};

// The nearest over several curves; the certificate is the largest of theirs (each curve's
// minimum is bounded below by its own distance - certified).
void keep_nearer(Nearest& best, std::size_t curve, std::size_t segment, double u, const Vec3& point,
                 double distance, double certified) {
  const double c = std::max(best.certified, certified);
  if (distance < best.distance) best = Nearest{curve, segment, u, point, distance, c};
  best.certified = c;
}

std::vector<Nearest> project_cpu(const std::vector<ReferenceCurve>& curves,
                                 const std::vector<Vec3>& queries, double tolerance) {
  std::vector<Nearest> best(queries.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::vector<BezierPiece> pieces = curves[c].pieces();
    const std::vector<ClosestPoint> found =
        closest_points(pieces, queries, {.tolerance = tolerance});
    for (std::size_t i = 0; i < queries.size(); ++i) {
      keep_nearer(best[i], c, found[i].segment, found[i].u, found[i].point, found[i].distance,
                  tolerance);
    }
  }
  return best;
}

#ifdef VKSPLINE_HAVE_GPU
std::vector<Nearest> project_gpu(const std::vector<ReferenceCurve>& curves,
                                 const std::vector<Vec3>& queries, const ProjectOptions& options) {
  const auto context = open_context(options.device, options.validation);
  gpu::ClosestPoints pass(*context);
  std::vector<Nearest> best(queries.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const ResidentTrackCurve resident(*context, curves[c]);
    for (std::size_t w = 0; w < resident.source_count(); ++w) {
      // find() makes the queries relative to the source's origin in double and adds it back
      // to the points.
      const std::vector<gpu::GpuClosestPoint> found =
          pass.find(resident.source(w), queries, {.tolerance = options.tolerance});
      for (std::size_t i = 0; i < queries.size(); ++i) {
        const ClosestPoint& n = found[i].nearest;
        keep_nearer(best[i], c, resident.first_segment(w) + n.segment, n.u, n.point, n.distance,
                    found[i].certified);
      }
    }
  }
  check_validation(*context);
  return best;
}
#endif

void put(std::string& line, double v) {
  char text[32];
  line.append(text, std::to_chars(text, text + sizeof text, v).ptr);
}

}  // namespace

int run_project(const ProjectOptions& options) {
  // Unused where the GPU backend is not built: gpu_backend() has refused gpu there.
  [[maybe_unused]] const bool gpu = gpu_backend(options.backend);
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw_bad_input("--tolerance must be finite and > 0");
  }
  const std::vector<Vec3> queries = read_points(options.points);
  const LoadedReferenceTrack loaded = load_reference_curves(options.curve);
  if (loaded.curves.empty()) throw_bad_input("the track has no curves");
  std::vector<Nearest> best;
#ifdef VKSPLINE_HAVE_GPU
  best = gpu ? project_gpu(loaded.curves, queries, options)
             : project_cpu(loaded.curves, queries, options.tolerance);
#else
  best = project_cpu(loaded.curves, queries, options.tolerance);
#endif
  const bool to_stdout = options.out.empty() || options.out == "-";
  // A file appears complete at finish() or not at all; a failed write (a full disk, a closed
  // pipe) on a file or standard output is an error, not a silent truncation.
  BufferedOutput out(options.out, false);
  const char* header = options.certified ? "query,curve,segment,u,x,y,z,distance,certified\n"
                                         : "query,curve,segment,u,x,y,z,distance\n";
  out.put(header, std::char_traits<char>::length(header));
  std::string line;
  for (std::size_t i = 0; i < best.size(); ++i) {
    const Nearest& n = best[i];
    line =
        std::to_string(i) + "," + std::to_string(n.curve) + "," + std::to_string(n.segment) + ",";
    put(line, n.u);
    for (int a = 0; a < 3; ++a) {
      line += ",";
      put(line, n.point[a]);
    }
    line += ",";
    put(line, n.distance);
    if (options.certified) {
      line += ",";
      put(line, n.certified);
    }
    line += "\n";
    out.put(line.data(), line.size());
  }
  out.finish();
  // The GPU's certificate is a float no less than the tolerance rounded to float.
  const double limit = std::max(options.tolerance, double(static_cast<float>(options.tolerance)));
  std::size_t above = 0;
  double largest = 0.0;
  for (const Nearest& n : best) {
    if (n.certified > limit) ++above;
    largest = std::max(largest, n.certified);
  }
  std::fprintf(stderr, "%s: %zu quer%s, %zu curve(s) (backend %s, tolerance %g)%s%s\n",
               options.curve.track.c_str(), queries.size(), queries.size() == 1 ? "y" : "ies",
               loaded.curves.size(), options.backend.c_str(), options.tolerance,
               to_stdout ? "" : " written to ", to_stdout ? "" : options.out.c_str());
  std::fprintf(stderr, "certified: %zu quer%s above the tolerance, the largest certificate %g\n",
               above, above == 1 ? "y" : "ies", largest);
  return 0;
}

}  // namespace vks::cli

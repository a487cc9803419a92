#include "svg_plot.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <glm/common.hpp>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace vks::cli {
namespace {

constexpr double kPanel = 420.0;  // panel size in SVG units
constexpr double kMargin = 24.0;  // inside each panel
constexpr double kTitle = 40.0;   // height of the title band
constexpr std::array<const char*, 6> kColours = {"#d62728", "#1f77b4", "#2ca02c",
                                                 "#9467bd", "#ff7f0e", "#8c564b"};

struct View {
  const char* name;
  int horizontal;  // coordinate index shown left to right
  int vertical;    // coordinate index shown bottom to top
};
constexpr std::array<View, 3> kViews = {{{"top (x right, y up)", 0, 1},
                                         {"front (x right, z up)", 0, 2},
                                         {"side (y right, z up)", 1, 2}}};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

void write_svg(const std::string& path, const std::string& title,
               const std::vector<PlotCurve>& curves) {
  Vec3 lo(INFINITY), hi(-INFINITY);
  for (const PlotCurve& curve : curves) {
    for (const auto* list : {&curve.control_points, &curve.samples}) {
      for (const Vec3& p : *list) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
  }
  if (!(lo.x <= hi.x)) lo = hi = Vec3(0.0);

  std::ostringstream svg;
  svg.precision(6);
  const double width = kPanel * 3.0;
  const double height = kPanel + kTitle;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << ' ' << height << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"12\" y=\"26\" font-family=\"sans-serif\" font-size=\"18\">" << escape(title)
      << "</text>\n";

  for (std::size_t v = 0; v < kViews.size(); ++v) {
    const View& view = kViews[v];
    const double x0 = kPanel * static_cast<double>(v);
    const double span_h = hi[view.horizontal] - lo[view.horizontal];
    const double span_v = hi[view.vertical] - lo[view.vertical];
    const double scale = (kPanel - 2.0 * kMargin) / std::max({span_h, span_v, 1e-300});
    // Centre the data in the panel; SVG's y grows downwards.
    const double off_h = x0 + kPanel / 2.0 - scale * (lo[view.horizontal] + span_h / 2.0);
    const double off_v = kTitle + kPanel / 2.0 + scale * (lo[view.vertical] + span_v / 2.0);
    auto project = [&](const Vec3& p, std::ostringstream& out) {
      out << off_h + scale * p[view.horizontal] << ',' << off_v - scale * p[view.vertical] << ' ';
    };
    svg << "<g>\n<rect x=\"" << x0 + 4 << "\" y=\"" << kTitle << "\" width=\"" << kPanel - 8
        << "\" height=\"" << kPanel - 4 << "\" fill=\"none\" stroke=\"#ccc\"/>\n"
        << "<text x=\"" << x0 + 10 << "\" y=\"" << kTitle + 16
        << "\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#555\">" << view.name
        << "</text>\n";
    for (std::size_t c = 0; c < curves.size(); ++c) {
      const PlotCurve& curve = curves[c];
      const char* colour = kColours[c % kColours.size()];
      std::ostringstream polygon, line;
      polygon.precision(6);
      line.precision(6);
      for (const Vec3& p : curve.control_points) project(p, polygon);
      for (const Vec3& p : curve.samples) project(p, line);
      svg << "<polyline points=\"" << polygon.str()
          << "\" fill=\"none\" stroke=\"#999\" stroke-width=\"0.8\" stroke-dasharray=\"4 3\"/>\n"
          << "<polyline points=\"" << line.str() << "\" fill=\"none\" stroke=\"" << colour
          << "\" stroke-width=\"1.6\"/>\n";
      for (const Vec3& p : curve.control_points) {
        svg << "<circle cx=\"" << off_h + scale * p[view.horizontal] << "\" cy=\""
            << off_v - scale * p[view.vertical] << "\" r=\"2.5\" fill=\"#333\"/>\n";
      }
    }
    svg << "</g>\n";
  }
  // Legend: one line per curve, in the first panel's lower left.
  for (std::size_t c = 0; c < curves.size() && c < 12; ++c) {
    svg << "<text x=\"12\" y=\"" << height - 12.0 - 14.0 * static_cast<double>(c)
        << "\" font-family=\"sans-serif\" font-size=\"12\" fill=\"" << kColours[c % kColours.size()]
        << "\">" << escape(curves[c].label) << "</text>\n";
  }
  svg << "</svg>\n";

  AtomicFile file(path, false);  // complete or not at all
  const std::string text = svg.str();
  if (std::fwrite(text.data(), 1, text.size(), file.file()) != text.size()) {
    throw std::runtime_error("write to '" + path + "' failed: " + std::strerror(errno));
  }
  file.commit();
}

}  // namespace vks::cli

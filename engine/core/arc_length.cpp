#include "vkspline/core/arc_length.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "vkspline/core/error.hpp"
#include "vkspline/core/rational_subdivision.hpp"

namespace vks {
namespace {

constexpr std::size_t kMaxPoints = static_cast<std::size_t>(kMaxNurbsDegree) + 1;
constexpr std::array<double, 12> kRhos = {1.5,  2.0,  3.0,  4.0,  6.0,   8.0,
                                          12.0, 16.0, 32.0, 64.0, 128.0, 256.0};

using Points = std::array<Vec4, kMaxPoints>;

// Splits `q` (p + 1 points) at 1/2: left and right halves (de Casteljau).
void halve(const Vec4* q, std::size_t p, Vec4* left, Vec4* right) {
  Points t{};
  for (std::size_t i = 0; i <= p; ++i) t[i] = q[i];
  left[0] = t[0];
  right[p] = t[p];
  for (std::size_t r = 1; r <= p; ++r) {
    for (std::size_t i = 0; i + r <= p; ++i) t[i] = 0.5 * (t[i] + t[i + 1]);
    left[r] = t[0];
    right[p - r] = t[p - r];
  }
}

// |dC/du| for the rational Bezier piece q at u.
double piece_speed(const Vec4* q, std::size_t p, double u) {
  Points d{};
  for (std::size_t i = 0; i <= p; ++i) d[i] = q[i];
  const double s = 1.0 - u;
  for (std::size_t r = 1; r < p; ++r) {
    for (std::size_t i = 0; i + r <= p; ++i) d[i] = s * d[i] + u * d[i + 1];
  }
  const Vec4 a = s * d[0] + u * d[1];
  const Vec4 h = static_cast<double>(p) * (d[1] - d[0]);
  const Vec3 c = Vec3(a) / a.w;
  return glm::length((Vec3(h) - h.w * c) / a.w);
}

double binomial(std::size_t n, std::size_t k) {
  double b = 1.0;
  for (std::size_t i = 1; i <= k; ++i)
    b = b * static_cast<double>(n - k + i) / static_cast<double>(i);
  return b;
}

}  // namespace

GaussRule gauss_legendre(int n) {
  if (n < 1 || n > kMaxGaussPoints) {
    throw_bad_input("Gauss-Legendre rules take 1 to " + std::to_string(kMaxGaussPoints) +
                    " points, got " + std::to_string(n));
  }
  GaussRule rule;
  rule.nodes.resize(static_cast<std::size_t>(n));
  rule.weights.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    // Root i of P_n, descending from the largest: Chebyshev guess, then Newton.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0;
      double p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1.0;
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-17) break;
    }
    // Recompute P_n' at the converged root for the weight.
    double p0 = 1.0;
    double p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1.0);
    const auto j = static_cast<std::size_t>(n - 1 - i);
    rule.nodes[j] = x;
    rule.weights[j] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return rule;
}

PanelBound gauss_panel_bound(std::span<const Vec4> panel, int n) {
  const std::size_t p = panel.size() - 1;
  // Taylor coefficients at t = 0 of the panel in t = 2 v - 1: P_j = C(p, j) times the j-th
  // backward difference of the left half's last j + 1 points (the j-th derivative at v = 1/2,
  // times (1/2)^j / j!).
  Points left{};
  Points right{};
  halve(panel.data(), p, left.data(), right.data());
  Points taylor{};
  for (std::size_t j = 0; j <= p; ++j) {
    Vec4 d(0.0);
    double sign = 1.0;
    for (std::size_t m = 0; m <= j; ++m) {
      d += sign * binomial(j, m) * left[p - m];
      sign = -sign;
    }
    taylor[j] = binomial(p, j) * d;
  }
  // N = W P' - W' P, degree <= 2p - 2 (coefficient k of t^k).
  std::array<Vec3, 2 * kMaxPoints> numerator{};
  const std::size_t degree_n = p >= 1 ? 2 * p - 2 : 0;
  for (std::size_t k = 0; k <= degree_n; ++k) {
    Vec3 sum(0.0);
    for (std::size_t i = 0; i <= k; ++i) {
      const std::size_t j = k - i;  // W_i * (j + 1) P_{j+1} - (i + 1) W_{i+1} P_j
      if (i <= p && j + 1 <= p)
        sum += taylor[i].w * static_cast<double>(j + 1) * Vec3(taylor[j + 1]);
      if (i + 1 <= p && j <= p)
        sum -= static_cast<double>(i + 1) * taylor[i + 1].w * Vec3(taylor[j]);
    }
    numerator[k] = sum;
  }
  const double n0 = glm::length(numerator[0]);
  const double w0 = taylor[0].w;
  PanelBound out;
  const RationalBound fallback = rational_bound(panel);
  out.bound = fallback.valid ? fallback.r1 : INFINITY;
  for (const double rho : kRhos) {
    const double a = 0.5 * (rho + 1.0 / rho);
    double dn = 0.0;
    double power = a;
    for (std::size_t k = 1; k <= degree_n; ++k, power *= a) dn += glm::length(numerator[k]) * power;
    double dw = 0.0;
    power = a;
    for (std::size_t j = 1; j <= p; ++j, power *= a) dw += std::abs(taylor[j].w) * power;
    if (!(dn < (std::numbers::sqrt2 - 1.0) * n0) || !(dw < w0)) break;  // larger rho: larger disk
    const double m = (n0 + dn) / ((w0 - dw) * (w0 - dw));
    const double bound = 8.0 * m * std::pow(rho, -2.0 * n) / (1.0 - 1.0 / rho);
    if (bound < out.bound) {
      out.bound = bound;
      out.certified = true;
      out.rho = rho;
    }
  }
  return out;
}

PiecesArcLength::PiecesArcLength(std::span<const BezierPiece> pieces, bool closed,
                                 const ArcLengthOptions& options)
    : closed_(closed), options_(options) {
  if (options.gauss_points < 1 || options.gauss_points > kMaxGaussPoints) {
    throw_bad_input("arc length: gauss_points must be 1 to " + std::to_string(kMaxGaussPoints));
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw_bad_input("arc length: the tolerance must be finite and > 0");
  }
  if (options.max_depth < 0 || options.max_depth > 40) {
    throw_bad_input("arc length: max_depth must be 0 to 40");
  }
  if (pieces.empty()) throw SplineError("arc length needs at least one piece");
  rule_ = gauss_legendre(options.gauss_points);
  points_.reserve(pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const auto& q = pieces[k].points;
    if (q.size() < 2 || q.size() > kMaxPoints) {
      throw SplineError("piece " + std::to_string(k) + " has " + std::to_string(q.size()) +
                        " points; arc length takes 2 to " + std::to_string(kMaxPoints));
    }
    for (const Vec4& v : q) {
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !(v.w > 0.0) ||
          !std::isfinite(v.w)) {
        throw SplineError("piece " + std::to_string(k) +
                          " has a non-finite coordinate or a weight not > 0");
      }
    }
    points_.push_back(q);
  }
  cumulative_.assign(1, 0.0);
  panel_begin_.assign(1, 0);
  for (std::size_t k = 0; k < points_.size(); ++k) build_piece(k, rule_);
}

void PiecesArcLength::build_piece(std::size_t k, const GaussRule& rule) {
  const std::vector<Vec4>& q = points_[k];
  const std::size_t p = q.size() - 1;
  const int n = options_.gauss_points;
  auto gauss = [&](double a, double b) {
    const double c = 0.5 * (a + b);
    const double h = 0.5 * (b - a);
    double sum = 0.0;
    for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
      sum += rule.weights[i] * (h * piece_speed(q.data(), p, c + h * rule.nodes[i]));
    }
    return sum;
  };
  const double whole = gauss(0.0, 1.0);
  struct Item {
    Points points;
    double a;
    double b;
    std::uint32_t depth;
  };
  std::vector<Item> stack;
  Item root{};
  std::copy(q.begin(), q.end(), root.points.begin());
  root.a = 0.0;
  root.b = 1.0;
  root.depth = 0;
  stack.push_back(root);
  double piece_length = 0.0;
  double piece_bound = 0.0;
  const std::size_t first = panels_.size();
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const PanelBound bound = gauss_panel_bound(std::span(item.points.data(), p + 1), n);
    const double allowed = options_.tolerance * (item.b - item.a) * whole;
    if (bound.bound > allowed && item.depth < static_cast<std::uint32_t>(options_.max_depth)) {
      Item left{};
      Item right{};
      halve(item.points.data(), p, left.points.data(), right.points.data());
      const double mid = 0.5 * (item.a + item.b);
      left.a = item.a;
      left.b = mid;
      right.a = mid;
      right.b = item.b;
      left.depth = right.depth = item.depth + 1;
      stack.push_back(right);  // left first: panels in order of u
      stack.push_back(left);
      continue;
    }
    if (panels_.size() >= options_.max_panels) {
      throw_limit("arc length: more than " + std::to_string(options_.max_panels) +
                  " panels (piece " + std::to_string(k) +
                  "): raise the tolerance or the Gauss points, or lower max_depth");
    }
    if (bound.bound > allowed) ++depth_limited_;
    if (!bound.certified) ++uncertified_;
    ArcPanel panel;
    panel.a = item.a;
    panel.b = item.b;
    panel.length = gauss(item.a, item.b);
    panel.bound = bound.bound;
    panel.certified = bound.certified;
    panel.depth = item.depth;
    panel_prefix_.push_back(piece_length);
    piece_length += panel.length;
    piece_bound += panel.bound;
    panels_.push_back(panel);
  }
  (void)first;
  panel_begin_.push_back(panels_.size());
  bound_prefix_.push_back(bound_);
  piece_bounds_.push_back(piece_bound);
  bound_ += piece_bound;
  cumulative_.push_back(cumulative_.back() + piece_length);
}

std::span<const ArcPanel> PiecesArcLength::panels(std::size_t k) const {
  return std::span(panels_).subspan(panel_begin_[k], panel_begin_[k + 1] - panel_begin_[k]);
}

double PiecesArcLength::speed(std::size_t k, double u) const {
  return piece_speed(points_[k].data(), points_[k].size() - 1, u);
}

double PiecesArcLength::arc_length_at(std::size_t k, double u, double* error) const {
  if (k >= piece_count() || !(u >= 0.0 && u <= 1.0)) {
    throw_bad_input("arc_length_at: piece " + std::to_string(k) + " at u = " + std::to_string(u) +
                    " is outside the curve");
  }
  const std::span<const ArcPanel> list = panels(k);
  auto it = std::upper_bound(list.begin(), list.end(), u,
                             [](double x, const ArcPanel& panel) { return x < panel.b; });
  if (it == list.end()) --it;
  const auto j = static_cast<std::size_t>(it - list.begin());
  const ArcPanel& panel = *it;
  const std::size_t index = panel_begin_[k] + j;
  double bound_before = bound_prefix_[k];
  for (std::size_t i = panel_begin_[k]; i < index; ++i) bound_before += panels_[i].bound;
  const double a = panel.a;
  const double h = 0.5 * (u - a);
  const double c = a + h;
  double partial = 0.0;
  for (std::size_t i = 0; i < rule_.nodes.size(); ++i)
    partial += rule_.weights[i] * h * speed(k, c + h * rule_.nodes[i]);
  if (error != nullptr) *error = bound_before + (u - a) / (panel.b - a) * panel.bound;
  return cumulative_[k] + panel_prefix_[index] + partial;
}

ArcLocation PiecesArcLength::locate(double s) const {
  ArcLocation out;
  const double total = length();
  s = std::clamp(s, 0.0, total);
  out.s = s;
  // Piece: the last k with S_k <= s (ties to the later piece at u = 0), but s = L of an open
  // curve stays on the last piece at u = 1.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t k = static_cast<std::size_t>(it - cumulative_.begin());
  k = k == 0 ? 0 : k - 1;
  if (k >= piece_count()) {
    out.piece = piece_count() - 1;
    out.u = 1.0;
    arc_length_at(out.piece, 1.0, &out.error);
    return out;
  }
  out.piece = k;
  const std::span<const ArcPanel> list = panels(k);
  const double r_piece = s - cumulative_[k];
  // Panel: the last one whose prefix is <= r.
  std::size_t j = 0;
  {
    std::size_t lo = 0;
    std::size_t hi = list.size();
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (panel_prefix_[panel_begin_[k] + mid] <= r_piece)
        lo = mid;
      else
        hi = mid;
    }
    j = lo;
  }
  const ArcPanel& panel = list[j];
  const std::size_t index = panel_begin_[k] + j;
  const double r = r_piece - panel_prefix_[index];
  auto partial = [&](double x) {
    const double h = 0.5 * (x - panel.a);
    const double c = panel.a + h;
    double sum = 0.0;
    for (std::size_t i = 0; i < rule_.nodes.size(); ++i)
      sum += rule_.weights[i] * h * speed(k, c + h * rule_.nodes[i]);
    return sum;
  };
  double lo = panel.a;
  double hi = panel.b;
  double x = panel.length > 0.0
                 ? panel.a + (panel.b - panel.a) * std::clamp(r / panel.length, 0.0, 1.0)
                 : panel.a;
  const double stop = std::ldexp(total, -48);
  double g = partial(x) - r;
  for (int iteration = 0; iteration < 60 && std::abs(g) > stop; ++iteration) {
    if (g > 0.0)
      hi = x;
    else
      lo = x;
    const double d = speed(k, x);
    double next = d > 0.0 ? x - g / d : lo - 1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == x) break;
    x = next;
    g = partial(x) - r;
  }
  out.u = x;
  double bound_before = bound_prefix_[k];
  for (std::size_t i = panel_begin_[k]; i < index; ++i) bound_before += panels_[i].bound;
  out.error = bound_before + (x - panel.a) / (panel.b - panel.a) * panel.bound + std::abs(g);
  return out;
}

std::uint64_t even_spacing_count(double length, double spacing, bool closed) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw_bad_input("the spacing must be finite and > 0");
  }
  if (!(length >= 0.0) || !std::isfinite(length)) throw_bad_input("the length must be finite");
  // m = #{i >= 0 : i D < L}.
  double m = std::ceil(length / spacing);
  while (m > 0.0 && (m - 1.0) * spacing >= length) m -= 1.0;
  while (m * spacing < length) m += 1.0;
  if (m >= 1.8e19) throw_limit("the spacing gives more points than 64 bits count");
  const auto count = static_cast<std::uint64_t>(m);
  return closed ? std::max<std::uint64_t>(count, 1) : count + 1;
}

EvenSpacing even_spacing(const PiecesArcLength& table, double spacing, std::uint64_t max_points) {
  EvenSpacing out;
  out.spacing = spacing;
  out.length = table.length();
  out.closed = table.closed();
  const std::uint64_t count = even_spacing_count(out.length, spacing, out.closed);
  if (count > max_points) {
    throw_limit("spacing " + std::to_string(spacing) + " on a curve of length " +
                std::to_string(out.length) + " gives " + std::to_string(count) +
                " points, more than the limit of " + std::to_string(max_points) +
                ": ask for a larger spacing");
  }
  out.points.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const bool end = !out.closed && i + 1 == count;
    const double s = end ? out.length : static_cast<double>(i) * spacing;
    const ArcLocation at = table.locate(s);
    SpacedPoint point;
    point.index = i;
    point.piece = at.piece;
    point.u = at.u;
    point.s = s;
    point.error = at.error;
    point.position = Vec3(rational_de_casteljau(table.piece_points(at.piece), at.u).position);
    out.worst_error = std::max(out.worst_error, at.error);
    out.points.push_back(point);
  }
  return out;
}

}  // namespace vks

// The GPU subdivision (gpu::Subdivider) against the CPU reference (vks::subdivide), and the
// guarantees checked on the GPU output itself, independently of the method.
//
// Ambiguity policy (docs/SUBDIVISION.md): the GPU decides in float32 what the CPU decides in
// double: a ceil() of a count, a split |p(u1) - p(u0)| > L, a camera-plane test. For every
// such decision the test runs the GPU's arithmetic again as a running error analysis (the
// exact value in double and a bound on how far any float32 evaluation of the same shader
// expressions can be from it) and calls the decision ambiguous when the CPU's value lies
// within that bound of the threshold. A segment with no ambiguous decision must match the
// CPU exactly: the same count and u values within their own derived bound (Recursive: the
// same u set, bit for bit); an ambiguous one may differ and is counted and printed.
#include "gpu/subdivider.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/track.hpp"
#include "error_bound.hpp"
#include "expect_error.hpp"
#include "gpu/buffer.hpp"
#include "gpu/detail/timing.hpp"
#include "gpu/resident_curve.hpp"
#include "gpu/scan.hpp"
#include "gpu_fixture.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;
using gpu::GpuVertex;

// ---------------------------------------------------------------------------------------
// Running error analysis of a float32 computation (Higham, Accuracy and Stability, 3.3).
// Fl holds the exact value v (in double) of an expression and a bound e on how far the GPU's
// float32 result of the same expression can be from it. Every + - * is correctly rounded
// (relative error u), a division is within 2.5 ulp (5u relative, Vulkan's precision table)
// and sqrt within 1/inversesqrt's 2 + 2.5 ulp (10u). kDouble covers the rounding of the
// double computations themselves (ours and the CPU reference's, which differ in order), and
// kFlush lavapipe's flushed denormals. The shaders mark these expressions `precise`, so the
// GPU rounds each operation once, as this analysis assumes; a sum the compiler may
// associate in any order gets an order-independent bound.

constexpr double kUnit = 0x1p-24;
constexpr double kDouble = 0x1p-48;
constexpr double kFlush = 0x1p-125;

struct Fl {
  double v = 0.0;
  double e = 0.0;
};

Fl rounded_op(double v, double e, double units) {
  return {v, e + (units * kUnit + kDouble) * (std::abs(v) + e) + kFlush};
}
// A value the GPU holds exactly (small integers, powers of two, exact weights).
Fl exact(double v) {
  return {v, 0.0};
}
// An input rounded once to float on the host.
Fl input(double v) {
  return {v, std::abs(static_cast<double>(static_cast<float>(v)) - v)};
}
Fl operator+(Fl a, Fl b) {
  return rounded_op(a.v + b.v, a.e + b.e, 1.0);
}
Fl operator-(Fl a, Fl b) {
  return rounded_op(a.v - b.v, a.e + b.e, 1.0);
}
Fl operator*(Fl a, Fl b) {
  return rounded_op(a.v * b.v, std::abs(a.v) * b.e + std::abs(b.v) * a.e + a.e * b.e, 1.0);
}
Fl operator/(Fl a, Fl b) {
  const double q = a.v / b.v;
  if (!(std::abs(b.v) > b.e)) return {q, std::numeric_limits<double>::infinity()};
  const double e =
      (std::abs(a.v) * b.e + std::abs(b.v) * a.e) / (std::abs(b.v) * (std::abs(b.v) - b.e));
  return rounded_op(q, e, 5.0);
}
// Multiplication by a power of two: exact but for underflow.
Fl scaled(Fl a, double power_of_two) {
  return {a.v * power_of_two, a.e * power_of_two + kFlush};
}
Fl fl_sqrt(Fl a) {
  const double v = std::sqrt(std::max(a.v, 0.0));
  const double hi = std::sqrt(std::max(a.v + a.e, 0.0));
  const double lo = std::sqrt(std::max(a.v - a.e, 0.0));
  return rounded_op(v, std::max(hi - v, v - lo), 10.0);
}
Fl fl_max(Fl a, Fl b) {
  return {std::max(a.v, b.v), std::max(a.e, b.e)};
}
Fl fl_min(Fl a, Fl b) {
  return {std::min(a.v, b.v), std::max(a.e, b.e)};
}
Fl fl_abs(Fl a) {
  return {std::abs(a.v), a.e};
}
// A sum of n terms in any association: |fl(sum) - sum| <= gamma_(n-1) sum |t_i| (Higham 4.2).
Fl sum_any_order(std::initializer_list<Fl> terms) {
  double v = 0.0, e = 0.0, magnitude = 0.0;
  for (const Fl& t : terms) {
    v += t.v;
    e += t.e;
    magnitude += std::abs(t.v) + t.e;
  }
  const double n = static_cast<double>(terms.size()) - 1.0;
  return {v, e + 1.001 * n * (kUnit + kDouble) * magnitude + n * kFlush};
}

using Fl3 = std::array<Fl, 3>;
using Fl2 = std::array<Fl, 2>;

template <std::size_t N>
std::array<Fl, N> operator-(const std::array<Fl, N>& a, const std::array<Fl, N>& b) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i] - b[i];
  return out;
}
template <std::size_t N>
std::array<Fl, N> operator+(const std::array<Fl, N>& a, const std::array<Fl, N>& b) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i] + b[i];
  return out;
}
template <std::size_t N>
std::array<Fl, N> operator*(Fl s, const std::array<Fl, N>& a) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = s * a[i];
  return out;
}
template <std::size_t N>
std::array<Fl, N> scaled(const std::array<Fl, N>& a, double power_of_two) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = scaled(a[i], power_of_two);
  return out;
}
Fl length_of(const Fl3& x) {
  return fl_sqrt(sum_any_order({x[0] * x[0], x[1] * x[1], x[2] * x[2]}));
}
Fl length_of(const Fl2& x) {
  return fl_sqrt(sum_any_order({x[0] * x[0], x[1] * x[1]}));
}

// The float32 quantities C = Mbez^-1 B and the geometry G of a segment, as the GPU gets them.
struct SegmentInputs {
  std::array<std::array<Fl, 4>, 4> c;  // c[i][r]
  std::array<Fl3, 4> g;
};

class Mirror {
 public:
  explicit Mirror(const Spline& spline) : spline_(&spline) {
    const glm::dmat4 b = basis_matrix(spline.spec().basis, spline.spec().tension);
    const glm::dmat4 c = glm::inverse(basis_matrix(BasisType::Bezier)) * b;
    for (int i = 0; i < 4; ++i) {
      for (int r = 0; r < 4; ++r)
        c_[static_cast<std::size_t>(i)][static_cast<std::size_t>(r)] = input(c[r][i]);
    }
    if (spline.spec().basis == BasisType::Natural) {
      tangent_bound_ =
          natural_tangent_bound(spline.points(), spline.natural_tangents(), spline.spec().closed);
      for (const Vec3& d : spline.natural_tangents()) {
        max_tangent_ = std::max({max_tangent_, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
      }
    }
  }

  // b_i = sum_r C_ir G_r, per coordinate.
  std::array<Fl3, 4> bezier(std::size_t k) const {
    const Segment g = spline_->geometry(k);
    std::array<Fl3, 4> gf;
    for (std::size_t r = 0; r < 4; ++r) {
      for (int j = 0; j < 3; ++j) {
        Fl x = input(g[r][j]);
        if (!tangent_bound_.empty() && r >= 2) {
          const std::size_t point = (k + r - 2) % spline_->points().size();
          x.e = tangent_bound_[point][j] + 0x1p-40 * max_tangent_;
        }
        gf[r][static_cast<std::size_t>(j)] = x;
      }
    }
    std::array<Fl3, 4> out;
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        out[i][j] = sum_any_order(
            {c_[i][0] * gf[0][j], c_[i][1] * gf[1][j], c_[i][2] * gf[2][j], c_[i][3] * gf[3][j]});
      }
    }
    return out;
  }

 private:
  const Spline* spline_;
  std::array<std::array<Fl, 4>, 4> c_;
  std::vector<Vec3> tangent_bound_;
  double max_tangent_ = 0.0;
};

// MaxLength: the speed bounds, their total S(1) and the count measure S(1) / L.
struct MaxLengthMirror {
  std::array<Fl, kSpeedBoundPieces> s;
  Fl total;
  Fl measure;
  // Bound on |S(u_gpu) - S(u_cpu)| of a break point, S the CPU's piecewise-linear integral.
  double break_error = 0.0;
  double round_error = 0.0;  // the GPU's rounding in placing one break point, in S-space
  double speed_error = 0.0;  // max_m |s_m (GPU) - s_m (CPU)|
};

MaxLengthMirror max_length_mirror(const std::array<Fl3, 4>& b, double length) {
  MaxLengthMirror out;
  const Fl three = exact(3.0);
  const Fl3 h0 = three * (b[1] - b[0]);
  const Fl3 h1 = three * (b[2] - b[1]);
  const Fl3 h2 = three * (b[3] - b[2]);
  auto blossom = [&](double a, double c) {
    const Fl w0 = exact((1.0 - a) * (1.0 - c));
    const Fl w1 = exact((1.0 - a) * c + a * (1.0 - c));
    const Fl w2 = exact(a * c);
    Fl3 out3;
    for (std::size_t j = 0; j < 3; ++j)
      out3[j] = sum_any_order({w0 * h0[j], w1 * h1[j], w2 * h2[j]});
    return out3;
  };
  double s_max = 0.0;
  out.total = exact(0.0);
  for (int m = 0; m < kSpeedBoundPieces; ++m) {
    const double a = m / static_cast<double>(kSpeedBoundPieces);
    const double c = (m + 1) / static_cast<double>(kSpeedBoundPieces);
    const Fl s = fl_max(fl_max(length_of(blossom(a, a)), length_of(blossom(a, c))),
                        length_of(blossom(c, c)));
    out.s[static_cast<std::size_t>(m)] = s;
    out.total = out.total + scaled(s, 1.0 / kSpeedBoundPieces);
    s_max = std::max(s_max, s.v);
  }
  out.measure = out.total / input(length);
  // Where the GPU puts u_i = S^-1(i S(1) / n). Let S_g be the piecewise-linear integral of
  // the GPU's float pieces, evaluated exactly. The GPU's own rounding, in S-space: target =
  // (S(1) i) / n within 6u S(1) (a product, a division), `below` (a running sum of at most
  // 8 pieces) within 7u S(1), the division within the piece 5u of the piece, and
  // u = (m + within) / 8 rounds by at most u, moving S by s_m u <= s_max u. The CPU's double
  // rounding is covered by 2^-40 S(1).
  const double total = out.total.v;
  out.round_error = 13.0 * kUnit * total + 6.0 * kUnit * s_max + 0x1p-40 * total + 1e-300;
  out.speed_error = 0.0;
  for (const Fl& s : out.s) out.speed_error = std::max(out.speed_error, s.e);
  // S_cpu - S_g is at most e(S(1)) anywhere, and the GPU's target i S_g(1)/n differs from
  // the CPU's i S_cpu(1)/n by at most e(S(1)) too.
  out.break_error = 2.0 * out.total.e + out.round_error;
  return out;
}

Fl flatness_mirror(const std::array<Fl3, 4>& b, double tolerance) {
  const Fl3 d0 = (b[2] - scaled(b[1], 2.0)) + b[0];
  const Fl3 d1 = (b[3] - scaled(b[2], 2.0)) + b[1];
  const Fl m = fl_max(length_of(d0), length_of(d1));
  return fl_sqrt((exact(0.75) * m) / input(tolerance));
}

struct ScreenMirror {
  Fl w_min;
  Fl measure;
};

ScreenMirror screen_mirror(const std::array<Fl3, 4>& b, const ScreenSpace& screen,
                           double tolerance) {
  std::array<std::array<Fl, 4>, 4> clip;  // clip[i] = VP (b_i, 1)
  for (std::size_t i = 0; i < 4; ++i) {
    for (int r = 0; r < 4; ++r) {
      const glm::dmat4& vp = screen.view_projection;
      clip[i][static_cast<std::size_t>(r)] =
          sum_any_order({input(vp[0][r]) * b[i][0], input(vp[1][r]) * b[i][1],
                         input(vp[2][r]) * b[i][2], input(vp[3][r])});
    }
  }
  ScreenMirror out;
  out.w_min = fl_min(fl_min(clip[0][3], clip[1][3]), fl_min(clip[2][3], clip[3][3]));
  if (!(out.w_min.v - out.w_min.e > 0.0)) {
    out.measure = {0.0, std::numeric_limits<double>::infinity()};
    return out;
  }
  const Fl2 half{input(0.5 * screen.viewport_width), input(0.5 * screen.viewport_height)};
  std::array<Fl2, 4> p;
  for (std::size_t i = 0; i < 4; ++i) p[i] = {half[0] * clip[i][0], half[1] * clip[i][1]};
  Fl2 q0;
  for (std::size_t j = 0; j < 2; ++j) {
    q0[j] = scaled(p[0][j] / clip[0][3] + p[3][j] / clip[3][3], 0.5);
  }
  std::array<Fl2, 4> r;
  for (std::size_t i = 0; i < 4; ++i) r[i] = p[i] - clip[i][3] * q0;
  const Fl radius =
      fl_max(fl_max(length_of(r[0]), length_of(r[1])), fl_max(length_of(r[2]), length_of(r[3]))) /
      out.w_min;
  const Fl d1p =
      fl_max(fl_max(length_of(r[1] - r[0]), length_of(r[2] - r[1])), length_of(r[3] - r[2]));
  const Fl d1w = fl_max(fl_max(fl_abs(clip[1][3] - clip[0][3]), fl_abs(clip[2][3] - clip[1][3])),
                        fl_abs(clip[3][3] - clip[2][3]));
  const Fl d2p = fl_max(length_of((r[2] - scaled(r[1], 2.0)) + r[0]),
                        length_of((r[3] - scaled(r[2], 2.0)) + r[1]));
  const Fl d2w = fl_max(fl_abs((clip[2][3] - scaled(clip[1][3], 2.0)) + clip[0][3]),
                        fl_abs((clip[3][3] - scaled(clip[2][3], 2.0)) + clip[1][3]));
  const Fl three = exact(3.0), six = exact(6.0);
  const Fl r1 = (three * d1p + radius * (three * d1w)) / out.w_min;
  const Fl r2 = ((six * d2p + scaled(r1, 2.0) * (three * d1w)) + radius * (six * d2w)) / out.w_min;
  out.measure = fl_sqrt(r2 / scaled(input(tolerance), 8.0));
  return out;
}

// Whether max(1, ceil(x)) can differ between two evaluations within `x`'s bound.
bool ceil_ambiguous(const Fl& x) {
  if (!std::isfinite(x.e)) return true;
  const double lo = std::max(1.0, std::ceil(x.v - x.e));
  const double hi = std::max(1.0, std::ceil(x.v + x.e));
  return lo != hi;
}

// ---------------------------------------------------------------------------------------
// Curves and comparisons

std::vector<Vec3> random_points(std::size_t n, double extent, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-extent, extent);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = Vec3(d(rng), d(rng), d(rng));
  return points;
}

double norm(const Vec3& v) {
  return glm::length(v);
}

Vec3 position_of(const GpuVertex& v) {
  return Vec3(v.position[0], v.position[1], v.position[2]);
}

// Vertices grouped by segment (the final u = 1 vertex of an open curve apart), checking the
// order contract on the way: segments non-decreasing, u increasing within a segment.
struct Grouped {
  std::vector<std::vector<double>> u;
  std::vector<std::vector<Vec3>> position;
  bool order_ok = true;
  bool final_ok = true;
};

Grouped group_gpu(const std::vector<GpuVertex>& vertices, std::size_t segments, bool closed) {
  Grouped out;
  out.u.resize(segments);
  out.position.resize(segments);
  const std::size_t body =
      closed ? vertices.size() : vertices.size() - std::min<std::size_t>(vertices.size(), 1);
  for (std::size_t i = 0; i < body; ++i) {
    const GpuVertex& v = vertices[i];
    if (v.segment >= segments) {
      out.order_ok = false;
      continue;
    }
    if (i > 0 && (vertices[i - 1].segment > v.segment ||
                  (vertices[i - 1].segment == v.segment && vertices[i - 1].u >= v.u))) {
      out.order_ok = false;
    }
    out.u[v.segment].push_back(v.u);
    out.position[v.segment].push_back(position_of(v));
  }
  if (!closed) {
    out.final_ok =
        !vertices.empty() && vertices.back().segment == segments - 1 && vertices.back().u == 1.0f;
  }
  return out;
}

// How many segments may be ambiguous, independently of the running error bound that decides
// which are (so that a bound grown too wide, which would excuse any count, fails): a count
// x = max(1, ceil(m)) is ambiguous when an integer lies within e of its measure m, and the
// float32 measures (some 30 roundings of coordinates of the curve's own extent) are good to
// kCountAccuracy relative; m falls anywhere between integers, so a segment is ambiguous with
// chance at most 2 kCountAccuracy m. A report allows the sum of those chances, plus a Poisson
// margin of 4 standard deviations and 2 (docs/SUBDIVISION.md measured 0 of 348 per mode).
constexpr double kCountAccuracy = 0x1p-16;

std::size_t ambiguity_cap(double expected) {
  return static_cast<std::size_t>(expected + 4.0 * std::sqrt(expected) + 2.0);
}

struct Report {
  std::size_t segments = 0;
  std::size_t ambiguous = 0;         // segments with an ambiguous decision
  double expected_ambiguous = 0.0;   // the sum of each segment's chance (kCountAccuracy)
  std::size_t differing = 0;         // ambiguous segments where GPU and CPU differ
  std::size_t count_mismatches = 0;  // unambiguous segments with another count: failures
  std::size_t u_mismatches = 0;      // unambiguous u outside its bound: failures
  std::size_t position_violations = 0;
  std::size_t guarantee_violations = 0;
  std::size_t decisions = 0;  // Recursive: split tests made
  std::size_t ambiguous_decisions = 0;
  double worst_position = 0.0;   // in bound units
  double worst_guarantee = 0.0;  // chord / allowed, deviation / allowed
  double worst_raw = 0.0;        // chord / L or deviation / T, no allowance
  std::string first_failure;

  void fail(const std::string& what) {
    if (first_failure.empty()) first_failure = what;
  }
  void merge(const Report& o) {
    segments += o.segments;
    ambiguous += o.ambiguous;
    expected_ambiguous += o.expected_ambiguous;
    differing += o.differing;
    count_mismatches += o.count_mismatches;
    u_mismatches += o.u_mismatches;
    position_violations += o.position_violations;
    guarantee_violations += o.guarantee_violations;
    decisions += o.decisions;
    ambiguous_decisions += o.ambiguous_decisions;
    worst_position = std::max(worst_position, o.worst_position);
    worst_guarantee = std::max(worst_guarantee, o.worst_guarantee);
    worst_raw = std::max(worst_raw, o.worst_raw);
    if (first_failure.empty()) first_failure = o.first_failure;
  }
  bool passed() const {
    return count_mismatches == 0 && u_mismatches == 0 && position_violations == 0 &&
           guarantee_violations == 0;
  }
  std::string summary() const {
    char text[400];
    if (decisions > 0) {
      std::snprintf(text, sizeof(text),
                    "%zu segments, %zu with an ambiguous decision (%zu differ); %zu of %zu split "
                    "decisions ambiguous; worst position %.3g bound",
                    segments, ambiguous, differing, ambiguous_decisions, decisions, worst_position);
    } else {
      std::snprintf(text, sizeof(text),
                    "%zu segments, %zu ambiguous (at most %zu allowed; %zu differ), worst "
                    "position %.3g bound, worst guarantee %.4g of allowed (%.4g raw)",
                    segments, ambiguous, ambiguity_cap(expected_ambiguous), differing,
                    worst_position, worst_guarantee, worst_raw);
    }
    return text;
  }
};

// Pixel coordinates of x (w > 0) and the norm of the pixel map's derivative there.
glm::dvec2 to_pixels(const ScreenSpace& screen, const Vec3& x) {
  const glm::dvec4 c = screen.view_projection * glm::dvec4(x, 1.0);
  return {(c.x / c.w + 1.0) * 0.5 * screen.viewport_width,
          (c.y / c.w + 1.0) * 0.5 * screen.viewport_height};
}
double pixel_lipschitz(const ScreenSpace& screen, const Vec3& x) {
  const glm::dmat4& m = screen.view_projection;
  const glm::dvec4 c = m * glm::dvec4(x, 1.0);
  double sum = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double half = 0.5 * (axis == 0 ? screen.viewport_width : screen.viewport_height);
    for (int j = 0; j < 3; ++j) {
      const double d = half * (m[j][axis] / c.w - c[axis] * m[j][3] / (c.w * c.w));
      sum += d * d;
    }
  }
  return std::sqrt(sum);
}
double distance_to_chord(const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

// Checks one GPU subdivision against the CPU reference under the ambiguity policy, and the
// mode's guarantee on the GPU output. `label` names the case in failure texts.
Report compare_bounded(const Spline& spline, const SubdivisionOptions& options,
                       const std::vector<GpuVertex>& gpu, const std::string& label) {
  const ReferenceEvaluator ref(spline);
  const ErrorBound bound(spline);
  const Mirror mirror(spline);
  const bool closed = spline.spec().closed;
  const std::size_t segments = ref.segment_count();
  const Subdivision cpu = subdivide(ref, closed, options);
  const Grouped g = group_gpu(gpu, segments, closed);
  Report report;
  report.segments = segments;
  if (!g.order_ok) report.fail(label + ": GPU vertices out of order");
  if (!g.final_ok) report.fail(label + ": an open curve must end with (S-1, u = 1)");
  if (!g.order_ok || !g.final_ok) ++report.count_mismatches;

  auto position_error = [&](std::size_t k, double u, const Vec3& p) {
    const SampleBound b = bound.at(k, u);
    const Vec3 d = glm::abs(p - ref.at(k, u).position);
    const double units = std::max({d.x / b.position.x, d.y / b.position.y, d.z / b.position.z});
    report.worst_position = std::max(report.worst_position, units);
    if (units > 1.0) {
      ++report.position_violations;
      report.fail(label + ": position outside the evaluator's bound at segment " +
                  std::to_string(k) + " u " + std::to_string(u));
    }
    return norm(b.position);
  };

  std::size_t cpu_index = 0;  // first CPU vertex of segment k
  for (std::size_t k = 0; k < segments; ++k) {
    const std::uint32_t n_cpu = cpu.counts[k];
    const auto n_gpu = static_cast<std::uint32_t>(g.u[k].size());
    const std::array<Fl3, 4> b = mirror.bezier(k);
    Fl measure;
    MaxLengthMirror ml;
    bool ambiguous = false;
    bool in_front = true;
    switch (options.mode) {
      case SubdivisionMode::MaxLength:
        ml = max_length_mirror(b, options.length);
        measure = ml.measure;
        break;
      case SubdivisionMode::Flatness:
        measure = flatness_mirror(b, options.tolerance);
        break;
      case SubdivisionMode::ScreenFlatness: {
        const ScreenMirror sm = screen_mirror(b, options.screen, options.tolerance);
        const double min_w = options.screen.min_w;
        const double min_w_error = std::abs(static_cast<double>(static_cast<float>(min_w)) - min_w);
        // In front for one side and maybe not for the other.
        ambiguous = std::abs(sm.w_min.v - min_w) <= sm.w_min.e + min_w_error ||
                    sm.w_min.v - sm.w_min.e <= 0.0;
        in_front = vks::screen_bound(ref.bezier(k), options.screen).in_front;
        measure = in_front ? sm.measure : flatness_mirror(b, options.screen.fallback_tolerance);
        break;
      }
      case SubdivisionMode::Recursive:
        break;
    }
    ambiguous = ambiguous || ceil_ambiguous(measure);
    report.ambiguous += ambiguous ? 1 : 0;
    report.expected_ambiguous +=
        std::isfinite(measure.v) ? std::min(1.0, 2.0 * kCountAccuracy * std::max(1.0, measure.v))
                                 : 1.0;
    if (n_gpu != n_cpu) {
      if (ambiguous) {
        ++report.differing;
      } else {
        ++report.count_mismatches;
        report.fail(label + ": segment " + std::to_string(k) + " has " + std::to_string(n_gpu) +
                    " lines on the GPU, " + std::to_string(n_cpu) + " on the CPU (measure " +
                    std::to_string(measure.v) + " +- " + std::to_string(measure.e) + ")");
      }
    } else {
      // The same count: the same break points, each within its bound.
      const auto bounds = speed_bounds(ref.bezier(k));
      for (std::uint32_t i = 0; i < n_gpu; ++i) {
        const double u_gpu = g.u[k][i];
        const double u_cpu = cpu.vertices[cpu_index + i].u;
        bool ok = true;
        if (options.mode == SubdivisionMode::MaxLength) {
          ok = std::abs(speed_bound_integral(bounds, u_gpu) -
                        speed_bound_integral(bounds, u_cpu)) <= ml.break_error;
        } else {
          ok = std::abs(u_gpu - u_cpu) <= 5.0 * kUnit * u_cpu;  // float(i) / float(n): 2.5 ulp
        }
        if (!ok) {
          ++report.u_mismatches;
          report.fail(label + ": segment " + std::to_string(k) + " break " + std::to_string(i) +
                      " at u " + std::to_string(u_gpu) + " on the GPU, " + std::to_string(u_cpu) +
                      " on the CPU");
        }
      }
    }
    cpu_index += n_cpu;

    // The guarantee, on the GPU's own vertices (any count): every line of segment k, from
    // each of its vertices to the next one (or to u = 1, where the next segment starts).
    const double gpu_n = std::max<double>(n_gpu, 1.0);
    for (std::uint32_t i = 0; i < n_gpu; ++i) {
      const double ua = g.u[k][i];
      const double ub = i + 1 < n_gpu ? static_cast<double>(g.u[k][i + 1]) : 1.0;
      const Vec3 pa = g.position[k][i];
      Vec3 pb;
      double eb = 0.0;
      if (i + 1 < n_gpu) {
        pb = g.position[k][i + 1];
        eb = position_error(k, ub, pb);
      } else if (k + 1 < segments && !g.u[k + 1].empty()) {
        pb = g.position[k + 1][0];  // (k + 1, u = 0): the same point as (k, 1)
        eb = norm(bound.at(k + 1, 0.0).position);
      } else if (!closed && k + 1 == segments) {
        pb = position_of(gpu.back());
        eb = position_error(k, 1.0, pb);
      } else if (closed && k + 1 == segments && !g.u[0].empty()) {
        pb = g.position[0][0];
        eb = norm(bound.at(0, 0.0).position);
      } else {
        continue;
      }
      const double ea = position_error(k, ua, pa);
      double allowed = 0.0, value = 0.0, raw = 0.0;
      if (options.mode == SubdivisionMode::MaxLength) {
        const double s1 = speed_bound_integral(speed_bounds(ref.bezier(k)), 1.0);
        value = norm(pb - pa);
        // The exact chord is at most S_cpu(ub) - S_cpu(ua) = [S_g(ub) - S_g(ua)] +
        // [(S_cpu - S_g)(ub) - (S_cpu - S_g)(ua)]: the first is the GPU's step S(1)/n, at most
        // L (1 + 6.1u) when the count is ceil(S(1)/L) in float (n >= S/L (1 - 5u)), plus its
        // rounding at both ends; the second at most max |s_cpu - s_gpu| (ub - ua). Only an
        // ambiguous count may leave the step above L, by the count's own bound.
        const double step =
            ambiguous ? std::max(options.length, (s1 + ml.total.e) / gpu_n) : options.length;
        allowed = step * (1.0 + 6.1 * kUnit) + 2.0 * ml.round_error + ml.speed_error * (ub - ua) +
                  ea + eb;
        raw = value / options.length;
      } else {
        // Interval widths: u = float(i) / float(n) is within 5u of i/n.
        const double widen = std::pow(1.0 + 10.0 * kUnit * gpu_n, 2.0);
        const double shortfall = ambiguous ? std::pow(std::max(1.0, measure.v / gpu_n), 2.0) : 1.0;
        for (int j = 1; j < 32; ++j) {
          const Vec3 q = ref.at(k, ua + (ub - ua) * j / 32.0).position;
          double d = 0.0, slack = std::max(ea, eb);
          double tolerance = options.tolerance;
          if (options.mode == SubdivisionMode::ScreenFlatness && in_front) {
            d = distance_to_chord(glm::dvec3(to_pixels(options.screen, q), 0.0),
                                  glm::dvec3(to_pixels(options.screen, pa), 0.0),
                                  glm::dvec3(to_pixels(options.screen, pb), 0.0));
            slack = std::max(ea * pixel_lipschitz(options.screen, pa),
                             eb * pixel_lipschitz(options.screen, pb)) *
                    1.01;
          } else {
            if (options.mode == SubdivisionMode::ScreenFlatness)
              tolerance = options.screen.fallback_tolerance;
            d = distance_to_chord(q, pa, pb);
          }
          const double a = tolerance * shortfall * widen + slack + 1e-300;
          if (d / a > value / std::max(allowed, 1e-300) || allowed == 0.0) {
            value = d;
            allowed = a;
          }
          raw = std::max(raw, d / tolerance);
        }
      }
      report.worst_raw = std::max(report.worst_raw, raw);
      const double ratio = value / allowed;
      report.worst_guarantee = std::max(report.worst_guarantee, ratio);
      if (!(ratio <= 1.0)) {
        ++report.guarantee_violations;
        report.fail(label + ": the guarantee fails at segment " + std::to_string(k) + " line " +
                    std::to_string(i) + ": " + std::to_string(value) + " > " +
                    std::to_string(allowed));
      }
    }
  }
  return report;
}

// The test's own recursion in double, recording for every decision whether float32 could
// take it the other way.
struct RecursionCase {
  std::vector<std::vector<double>> u;  // per segment
  std::vector<bool> ambiguous;         // per segment
  std::size_t at_limit = 0;
  std::size_t decisions = 0;
  std::size_t ambiguous_decisions = 0;
};

void recurse(const ReferenceEvaluator& ref, const ErrorBound& bound, std::size_t k, double u0,
             double u1, std::uint32_t depth, const SubdivisionOptions& options, RecursionCase& out,
             bool& hit) {
  const Vec3 p0 = ref.at(k, u0).position, p1 = ref.at(k, u1).position;
  const Vec3 e0 = bound.at(k, u0).position, e1 = bound.at(k, u1).position;
  Fl3 chord;
  for (int j = 0; j < 3; ++j)
    chord[static_cast<std::size_t>(j)] = Fl{p1[j], e1[j]} - Fl{p0[j], e0[j]};
  const Fl d = length_of(chord);
  const double l_error =
      std::abs(static_cast<double>(static_cast<float>(options.length)) - options.length);
  ++out.decisions;
  if (std::abs(d.v - options.length) <= d.e + l_error) {
    out.ambiguous[k] = true;
    ++out.ambiguous_decisions;
  }
  if (glm::length(p1 - p0) > options.length) {
    if (depth < options.max_depth) {
      const double um = 0.5 * (u0 + u1);
      recurse(ref, bound, k, u0, um, depth + 1, options, out, hit);
      recurse(ref, bound, k, um, u1, depth + 1, options, out, hit);
      return;
    }
    hit = true;
  }
  out.u[k].push_back(u0);
}

Report compare_recursive(const Spline& spline, const SubdivisionOptions& options,
                         const std::vector<GpuVertex>& gpu,
                         const gpu::GpuSubdivisionSummary& summary, const std::string& label) {
  const ReferenceEvaluator ref(spline);
  const ErrorBound bound(spline);
  const std::size_t segments = ref.segment_count();
  RecursionCase expected;
  expected.u.resize(segments);
  expected.ambiguous.assign(segments, false);
  for (std::size_t k = 0; k < segments; ++k) {
    bool hit = false;
    recurse(ref, bound, k, 0.0, 1.0, 0, options, expected, hit);
    expected.at_limit += hit ? 1 : 0;
  }
  // The emulation is the CPU reference's algorithm: check that it is.
  const Subdivision cpu = subdivide(ref, spline.spec().closed, options);
  Report report;
  report.segments = segments;
  report.decisions = expected.decisions;
  report.ambiguous_decisions = expected.ambiguous_decisions;
  std::size_t index = 0;
  for (std::size_t k = 0; k < segments; ++k) {
    for (double u : expected.u[k]) {
      if (index >= cpu.vertices.size() || cpu.vertices[index].u != u) {
        report.fail(label + ": the test's recursion differs from vks::subdivide");
        ++report.count_mismatches;
      }
      ++index;
    }
  }
  const Grouped g = group_gpu(gpu, segments, spline.spec().closed);
  if (!g.order_ok || !g.final_ok) {
    ++report.count_mismatches;
    report.fail(label + ": GPU vertices out of order or without the final vertex");
  }
  bool any_ambiguous = false;
  for (std::size_t k = 0; k < segments; ++k) {
    std::vector<double> gpu_u(g.u[k].begin(), g.u[k].end());
    if (expected.ambiguous[k]) {
      any_ambiguous = true;
      ++report.ambiguous;
      if (gpu_u != expected.u[k]) ++report.differing;
    } else if (gpu_u != expected.u[k]) {
      ++report.u_mismatches;
      report.fail(label + ": segment " + std::to_string(k) + " has " +
                  std::to_string(gpu_u.size()) + " GPU break points, " +
                  std::to_string(expected.u[k].size()) + " on the CPU, and no ambiguous decision");
    }
    for (std::size_t i = 0; i < g.u[k].size(); ++i) {
      const double u = g.u[k][i];
      const Vec3 d = glm::abs(g.position[k][i] - ref.at(k, u).position);
      const Vec3 b = bound.at(k, u).position;
      const double units = std::max({d.x / b.x, d.y / b.y, d.z / b.z});
      report.worst_position = std::max(report.worst_position, units);
      if (units > 1.0) {
        ++report.position_violations;
        report.fail(label + ": recursive vertex outside the evaluator's bound");
      }
    }
  }
  if (!any_ambiguous && summary.segments_at_depth_limit != expected.at_limit) {
    ++report.count_mismatches;
    report.fail(label + ": " + std::to_string(summary.segments_at_depth_limit) +
                " segments at the depth limit on the GPU, " + std::to_string(expected.at_limit) +
                " on the CPU");
  }
  return report;
}

// A camera at (0, -d, 0.3 d) looking at the origin, 60 degree vertical field of view.
ScreenSpace perspective_camera(double distance, double width, double height) {
  ScreenSpace screen;
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(0.0, -distance, 0.3 * distance), glm::dvec3(0.0), glm::dvec3(0, 0, 1));
  screen.view_projection = glm::perspective(glm::radians(60.0), width / height, 0.1, 1e4) * view;
  screen.viewport_width = width;
  screen.viewport_height = height;
  return screen;
}

struct Case {
  BasisType basis;
  bool closed;
  std::size_t n;
};
const Case kCases[] = {{BasisType::CatmullRom, false, 12}, {BasisType::CatmullRom, true, 9},
                       {BasisType::BSpline, false, 10},    {BasisType::BSpline, true, 8},
                       {BasisType::Bezier, false, 10},     {BasisType::Bezier, true, 9},
                       {BasisType::Hermite, false, 10},    {BasisType::Natural, false, 8},
                       {BasisType::Natural, true, 8}};

std::string describe(const Case& c, const std::string& what) {
  return std::string(basis_name(c.basis)) + (c.closed ? " closed " : " open ") + what;
}

// ---------------------------------------------------------------------------------------

class GpuScan : public GpuTest {};

std::vector<std::uint32_t> run_scan(gpu::Context& context, const gpu::ExclusiveScan& scan,
                                    const std::vector<std::uint32_t>& values,
                                    std::uint32_t& total) {
  const gpu::Buffer data = gpu::upload_device_local(
      context, std::as_bytes(std::span(values)),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  const VkDeviceSize bytes = std::max<VkDeviceSize>(values.size() * 4, 16);
  const gpu::Buffer readback(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             gpu::MemoryUse::Readback);
  std::unique_ptr<gpu::ExclusiveScan::Recording> recording;
  context.submit_and_wait([&](VkCommandBuffer cb) {
    recording = scan.record(cb, data.get(), values.size());
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         0, 1, &barrier, 0, nullptr, 0, nullptr);
    if (!values.empty()) {
      const VkBufferCopy copy{0, 0, values.size() * 4};
      vkCmdCopyBuffer(cb, data.get(), readback.get(), 1, &copy);
    }
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &barrier, 0, nullptr, 0, nullptr);
  });
  total = recording->read_total();
  readback.invalidate_for_host_reads();
  std::vector<std::uint32_t> out(values.size());
  if (!out.empty()) std::memcpy(out.data(), readback.mapped(), values.size() * 4);
  return out;
}

TEST_F(GpuScan, matches_a_cpu_prefix_sum_across_block_boundaries) {
  const gpu::ExclusiveScan scan(context());
  std::mt19937 rng(42);
  // Blocks are 256 values: one level up to 256, two up to 65536, three beyond.
  for (std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256}, std::size_t{257},
        std::size_t{65535}, std::size_t{65536}, std::size_t{65537}, std::size_t{1000003}}) {
    std::uniform_int_distribution<std::uint32_t> d(0, 1000);
    std::vector<std::uint32_t> values(n);
    for (auto& v : values) v = d(rng);
    std::uint32_t total = 0;
    const auto scanned = run_scan(context(), scan, values, total);
    std::uint64_t sum = 0;
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (scanned[i] != sum) ++wrong;
      sum += values[i];
    }
    EXPECT_EQ(wrong, 0u) << "n = " << n;
    EXPECT_EQ(total, sum) << "n = " << n;
  }
}

TEST_F(GpuScan, saturates_instead_of_wrapping) {
  const gpu::ExclusiveScan scan(context());
  std::vector<std::uint32_t> values(1000, 0);
  values[10] = 0x80000000u;
  values[700] = 0x80000000u;  // the sum passes 2^32 here
  values[900] = 5;
  std::uint32_t total = 0;
  const auto scanned = run_scan(context(), scan, values, total);
  EXPECT_EQ(total, VKS_SCAN_SATURATED);
  EXPECT_EQ(scanned[11], 0x80000000u);
  EXPECT_EQ(scanned[700], 0x80000000u);
  EXPECT_EQ(scanned[701], VKS_SCAN_SATURATED);
  EXPECT_EQ(scanned[999], VKS_SCAN_SATURATED);
}

// ---------------------------------------------------------------------------------------

class SubdividerTest : public GpuTest {
 protected:
  static void TearDownTestSuite() { shared_.reset(); }
  // One subdivider for the suite (its pipelines compile once), gone before the context.
  static gpu::Subdivider& subdivider() {
    if (!shared_) shared_ = std::make_unique<gpu::Subdivider>(context());
    return *shared_;
  }

 private:
  static std::unique_ptr<gpu::Subdivider> shared_;
};
std::unique_ptr<gpu::Subdivider> SubdividerTest::shared_;

struct RunResult {
  std::vector<GpuVertex> vertices;
  gpu::GpuSubdivisionSummary summary;
};

RunResult run_gpu(gpu::Subdivider& subdivider, const gpu::ResidentCurve& curve,
                  const CurveSpec& spec, const SubdivisionOptions& options) {
  RunResult out;
  out.vertices = gpu::subdivide_all(subdivider, {curve, spec}, options, &out.summary);
  return out;
}

TEST_F(SubdividerTest, bounded_modes_match_the_cpu_and_keep_their_guarantees) {
  Report max_length, flatness, screen;
  for (const Case& c : kCases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const auto points = random_points(c.n, extent, 7);
      const CurveSpec spec{c.basis, 0.5, c.closed};
      const Spline spline(points, spec);
      const gpu::ResidentCurve curve(context(), points);
      for (double fraction : {0.3, 0.02}) {
        SubdivisionOptions options;
        options.mode = SubdivisionMode::MaxLength;
        options.length = fraction * extent;
        const RunResult r = run_gpu(subdivider(), curve, spec, options);
        const Report rep = compare_bounded(spline, options, r.vertices, describe(c, "max-length"));
        EXPECT_TRUE(rep.passed()) << rep.first_failure;
        EXPECT_EQ(r.summary.vertex_count, r.vertices.size());
        max_length.merge(rep);
      }
      for (double fraction : {1e-2, 1e-4}) {
        SubdivisionOptions options;
        options.mode = SubdivisionMode::Flatness;
        options.tolerance = fraction * extent;
        const RunResult r = run_gpu(subdivider(), curve, spec, options);
        const Report rep = compare_bounded(spline, options, r.vertices, describe(c, "flatness"));
        EXPECT_TRUE(rep.passed()) << rep.first_failure;
        flatness.merge(rep);
      }
      {
        SubdivisionOptions options;
        options.mode = SubdivisionMode::ScreenFlatness;
        options.tolerance = 0.5;
        options.screen = perspective_camera(6.0 * extent, 1920, 1080);
        options.screen.fallback_tolerance = 1e-3 * extent;
        const RunResult r = run_gpu(subdivider(), curve, spec, options);
        const Report rep = compare_bounded(spline, options, r.vertices, describe(c, "screen"));
        EXPECT_TRUE(rep.passed()) << rep.first_failure;
        EXPECT_EQ(r.summary.segments_behind_camera, 0u);
        screen.merge(rep);
      }
    }
  }
  std::cout << "[ subdiv   ] max-length: " << max_length.summary() << "\n"
            << "[ subdiv   ] flatness:   " << flatness.summary() << "\n"
            << "[ subdiv   ] screen:     " << screen.summary() << "\n";
  // An ambiguous segment is excused from matching the CPU: their number is capped.
  for (const Report* r : {&max_length, &flatness, &screen}) {
    EXPECT_LE(r->ambiguous, ambiguity_cap(r->expected_ambiguous)) << r->summary();
  }
  RecordProperty("max_length", max_length.summary());
  RecordProperty("flatness", flatness.summary());
  RecordProperty("screen", screen.summary());
}

TEST_F(SubdividerTest, recursive_gives_the_cpu_u_set_outside_ambiguous_decisions) {
  // Lines of 1/2 to 1/250 of the points' extent: the shorter the line against the
  // coordinates, the wider the float32 window around L (the evaluator's bound is relative
  // to the coordinates), the more decisions are ambiguous.
  const double fractions[] = {0.5, 0.05, 0.004};
  Report per_fraction[3];
  for (const Case& c : kCases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const auto points = random_points(c.n, extent, 3);
      const CurveSpec spec{c.basis, 0.5, c.closed};
      const Spline spline(points, spec);
      const gpu::ResidentCurve curve(context(), points);
      for (int f = 0; f < 3; ++f) {
        SubdivisionOptions options;
        options.mode = SubdivisionMode::Recursive;
        options.length = fractions[f] * extent;
        const RunResult r = run_gpu(subdivider(), curve, spec, options);
        const Report rep =
            compare_recursive(spline, options, r.vertices, r.summary, describe(c, "recursive"));
        EXPECT_TRUE(rep.passed()) << rep.first_failure;
        EXPECT_GT(r.summary.levels, 0u);
        per_fraction[f].merge(rep);
      }
    }
  }
  for (int f = 0; f < 3; ++f) {
    const std::string name =
        "recursive L = " + std::to_string(fractions[f]).substr(0, 5) + " extent";
    std::cout << "[ subdiv   ] " << name << ": " << per_fraction[f].summary() << "\n";
    RecordProperty(name, per_fraction[f].summary());
  }
}

TEST_F(SubdividerTest, recursive_reports_the_depth_limit_like_the_cpu) {
  const auto points = random_points(6, 10.0, 3);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const Spline spline(points, spec);
  const gpu::ResidentCurve curve(context(), points);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Recursive;
  options.length = 1e-6;
  options.max_depth = 4;
  const RunResult r = run_gpu(subdivider(), curve, spec, options);
  EXPECT_EQ(r.summary.segments_at_depth_limit, spline.segment_count());
  EXPECT_EQ(r.summary.levels, 5u);
  EXPECT_EQ(r.vertices.size(), spline.segment_count() * 16 + 1);
  const Report rep = compare_recursive(spline, options, r.vertices, r.summary, "depth limit");
  EXPECT_TRUE(rep.passed()) << rep.first_failure;
  // The deepest level the GPU represents exactly, and one more refused.
  options.max_depth = gpu::Subdivider::kMaxDepth;
  options.length = 0.5;
  EXPECT_NO_THROW(run_gpu(subdivider(), curve, spec, options));
  options.max_depth = gpu::Subdivider::kMaxDepth + 1;
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::BadInput);
}

TEST_F(SubdividerTest, recursive_flaw_draws_a_loop_segment_as_one_line_on_the_gpu_too) {
  const std::vector<Vec3> loop = {{0, 0, 0}, {3, 3, 0}, {-3, 3, 0}, {0, 0, 0}};
  const CurveSpec spec{BasisType::Bezier, 0.5, false};
  const gpu::ResidentCurve curve(context(), loop);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Recursive;
  options.length = 0.01;
  const RunResult recursive = run_gpu(subdivider(), curve, spec, options);
  EXPECT_EQ(recursive.vertices.size(), 2u) << "the classic test sees |p(1) - p(0)| = 0 and stops";
  options.mode = SubdivisionMode::MaxLength;
  const RunResult bounded = run_gpu(subdivider(), curve, spec, options);
  EXPECT_GT(bounded.vertices.size(), 200u) << "the guaranteed mode follows the loop";
}

TEST_F(SubdividerTest, max_length_count_stays_within_twice_the_ideal) {
  for (const Case& c : kCases) {
    const auto points = random_points(c.n, 10.0, 11);
    const CurveSpec spec{c.basis, 0.5, c.closed};
    const Spline spline(points, spec);
    const ReferenceEvaluator ref(spline);
    double arc = 0.0;
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      Vec3 prev = ref.at(k, 0.0).position;
      for (int i = 1; i <= 4000; ++i) {
        const Vec3 p = ref.at(k, i / 4000.0).position;
        arc += glm::length(p - prev);
        prev = p;
      }
    }
    const gpu::ResidentCurve curve(context(), points);
    SubdivisionOptions options;
    options.mode = SubdivisionMode::MaxLength;
    options.length = arc / 2000.0;
    const RunResult r = run_gpu(subdivider(), curve, spec, options);
    const double lines = static_cast<double>(r.vertices.size() - (c.closed ? 0 : 1));
    const double ideal = arc / options.length;
    EXPECT_GE(lines, ideal * 0.999) << describe(c, "");
    EXPECT_LE(lines, 2.0 * ideal) << describe(c, "");
  }
}

TEST_F(SubdividerTest, degenerate_segments_give_correct_minimal_output) {
  struct Shape {
    const char* name;
    std::vector<Vec3> points;
  };
  const Shape shapes[] = {
      {"one point", {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}},
      {"collinear", {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}},
      {"collinear backtrack", {{0, 0, 0}, {3, 0, 0}, {-1, 0, 0}, {2, 0, 0}}},
      {"cusp", {{0, 0, 0}, {2, 2, 0}, {0, 2, 0}, {2, 0, 0}}},
      {"huge", {{1e6, -1e6, 5e5}, {-1e6, 1e6, 1e6}, {1e6, 1e6, -1e6}, {-1e6, -1e6, 0}}},
      {"tiny", {{1e-3, 0, 0}, {0, 1e-3, 0}, {-1e-3, 0, 1e-3}, {0, -1e-3, 0}}},
      {"tiny far away",
       {{1e4, 1e4, 0}, {1e4 + 1e-3, 1e4, 0}, {1e4, 1e4 + 1e-3, 0}, {1e4, 1e4, 1e-3}}},
  };
  const CurveSpec spec{BasisType::Bezier, 0.5, false};
  for (const Shape& shape : shapes) {
    const Spline spline(shape.points, spec);
    const gpu::ResidentCurve curve(context(), shape.points);
    double extent = 0.0;
    for (const Vec3& p : shape.points) extent = std::max(extent, norm(p - shape.points[0]));
    const double scale = extent > 0.0 ? extent : 1.0;
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::Recursive}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.05 * scale;
      options.tolerance = 1e-3 * scale;
      const RunResult r = run_gpu(subdivider(), curve, spec, options);
      ASSERT_GE(r.vertices.size(), 2u) << shape.name;
      EXPECT_EQ(r.vertices.back().u, 1.0f) << shape.name;
      const Report rep = mode == SubdivisionMode::Recursive
                             ? compare_recursive(spline, options, r.vertices, r.summary, shape.name)
                             : compare_bounded(spline, options, r.vertices, shape.name);
      EXPECT_TRUE(rep.passed()) << rep.first_failure;
      if (extent == 0.0) {
        EXPECT_EQ(r.vertices.size(), 2u) << shape.name << ": a point is one line";
      }
    }
  }
}

TEST_F(SubdividerTest, bad_lengths_and_tolerances_are_refused_before_any_work) {
  const auto points = random_points(6, 1.0, 1);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const gpu::ResidentCurve curve(context(), points);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf, 1e-60, 1e60}) {
    for (auto mode : {SubdivisionMode::Recursive, SubdivisionMode::MaxLength,
                      SubdivisionMode::Flatness, SubdivisionMode::ScreenFlatness}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = bad;
      options.tolerance = bad;
      EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::BadInput) << bad;
    }
  }
  // Too few points for the basis, a non-finite tension.
  EXPECT_THROW(run_gpu(subdivider(), curve, {BasisType::Bezier, 0.5, false}, {}), SplineError);
  EXPECT_THROW(run_gpu(subdivider(), curve, {BasisType::CatmullRom, nan, false}, {}), SplineError);
}

TEST_F(SubdividerTest, huge_outputs_are_refused_without_allocating_them) {
  const auto points = random_points(8, 1e6, 1);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const gpu::ResidentCurve curve(context(), points);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::MaxLength;
  options.length = 1e-3;  // ~1e10 lines a segment: the counts saturate
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  options.length = 1.0;  // ~1e7 lines in all: above a small limit
  options.max_vertices = 100000;
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  options.mode = SubdivisionMode::Flatness;
  options.tolerance = 1e-6;
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  options.mode = SubdivisionMode::Recursive;
  options.length = 1.0;
  options.max_depth = 24;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10))
      << "the recursion must stop at the budget, level by level";
}

TEST_F(SubdividerTest, resident_polyline_draw_command_holds_the_vertex_count) {
  const auto points = random_points(40, 5.0, 9);
  const gpu::ResidentCurve curve(context(), points);
  for (const CurveSpec& spec :
       {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, true}}) {
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::Recursive}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.2;
      options.tolerance = 1e-3;
      const RunResult streamed = run_gpu(subdivider(), curve, spec, options);
      const std::uint64_t total = streamed.vertices.size();
      gpu::GpuSubdivisionSummary summary;
      const gpu::ResidentPolyline resident =
          subdivider().subdivide_resident({curve, spec}, options, total + 100, &summary);
      const gpu::layout::SubdivideHeader header = resident.read_header();
      EXPECT_EQ(header.vertex_count, total);
      EXPECT_EQ(header.instance_count, 1u);
      EXPECT_EQ(header.first_vertex, 0u);
      EXPECT_EQ(header.first_instance, 0u);
      EXPECT_EQ(header.total, total);
      EXPECT_EQ(summary.vertex_count, total);
      const std::vector<GpuVertex> read = resident.read_vertices(total);
      ASSERT_EQ(read.size(), total);
      EXPECT_EQ(0, std::memcmp(read.data(), streamed.vertices.data(), total * sizeof(GpuVertex)))
          << "resident and streamed vertices differ";
      // A buffer too small: the draw covers what fits, the header tells the truth.
      const gpu::ResidentPolyline small =
          subdivider().subdivide_resident({curve, spec}, options, total / 3);
      const gpu::layout::SubdivideHeader cut = small.read_header();
      EXPECT_EQ(cut.vertex_count, total / 3);
      EXPECT_EQ(cut.total, total);
      const std::vector<GpuVertex> part = small.read_vertices(total / 3);
      EXPECT_EQ(
          0, std::memcmp(part.data(), streamed.vertices.data(), part.size() * sizeof(GpuVertex)));
    }
  }
  EXPECT_ERROR(subdivider().subdivide_resident({curve, {}}, {}, 0), vks::ErrorCode::BadInput);
}

TEST_F(SubdividerTest, small_chunks_stream_the_vertices_of_one_chunk) {
  const auto points = random_points(60, 5.0, 4);
  const gpu::ResidentCurve curve(context(), points);
  for (bool staged : {false, true}) {
    gpu::SubdividerOptions small;
    small.max_chunk_bytes = 100 * sizeof(GpuVertex);
    small.force_staged_readback = staged;
    gpu::Subdivider chunked(context(), small);
    EXPECT_EQ(chunked.chunk_bytes(), 100 * sizeof(GpuVertex));
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::Recursive}) {
      for (const CurveSpec& spec :
           {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::BSpline, 0.5, true},
            CurveSpec{BasisType::Natural, 0.5, false}}) {
        SubdivisionOptions options;
        options.mode = mode;
        options.length = 0.3;
        options.tolerance = 1e-3;
        const RunResult whole = run_gpu(subdivider(), curve, spec, options);
        std::vector<GpuVertex> parts;
        std::size_t chunks = 0, largest = 0;
        chunked.subdivide({curve, spec}, options,
                          [&](std::span<const GpuVertex> v, std::uint64_t first) {
                            EXPECT_EQ(first, parts.size());
                            parts.insert(parts.end(), v.begin(), v.end());
                            largest = std::max(largest, v.size());
                            ++chunks;
                          });
        ASSERT_EQ(parts.size(), whole.vertices.size());
        EXPECT_GE(chunks, (whole.vertices.size() + 99) / 100);
        EXPECT_LE(largest, 100u);
        EXPECT_EQ(
            0, std::memcmp(parts.data(), whole.vertices.data(), parts.size() * sizeof(GpuVertex)))
            << basis_name(spec.basis) << (staged ? " staged" : " direct");
      }
    }
  }
}

TEST_F(SubdividerTest, uploads_no_control_points) {
  const auto points = random_points(50, 3.0, 8);
  const gpu::ResidentCurve curve(context(), points);
  subdivider();  // its construction uploads the natural solver's pivot table, once
  const std::uint64_t before = context().bytes_uploaded();
  for (const CurveSpec& spec :
       {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, false},
        CurveSpec{BasisType::Natural, 0.5, true}}) {
    for (auto mode : {SubdivisionMode::MaxLength, SubdivisionMode::Flatness,
                      SubdivisionMode::Recursive, SubdivisionMode::ScreenFlatness}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.3;
      options.tolerance = mode == SubdivisionMode::ScreenFlatness ? 1.0 : 1e-3;
      options.screen = perspective_camera(20.0, 800, 600);
      run_gpu(subdivider(), curve, spec, options);
      subdivider().subdivide_resident({curve, spec}, options, 1000);
    }
  }
  EXPECT_EQ(context().bytes_uploaded(), before);
}

TEST_F(SubdividerTest, screen_flatness_falls_back_behind_the_camera_like_the_cpu) {
  ScreenSpace screen;
  screen.view_projection = glm::perspective(glm::radians(60.0), 1.0, 0.1, 100.0) *
                           glm::lookAt(glm::dvec3(0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  screen.viewport_width = 1000;
  screen.viewport_height = 1000;
  screen.fallback_tolerance = 0.01;
  const std::vector<Vec3> points = {{-1, 5, 0}, {0, 6, 0},  {1, 5, 0},  {1, 2, 0},
                                    {1, -3, 0}, {0, -4, 0}, {-1, -3, 0}};
  const CurveSpec spec{BasisType::Bezier, 0.5, false};
  const Spline spline(points, spec);
  const gpu::ResidentCurve curve(context(), points);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::ScreenFlatness;
  options.tolerance = 1.0;
  options.screen = screen;
  const RunResult r = run_gpu(subdivider(), curve, spec, options);
  EXPECT_EQ(r.summary.segments_behind_camera, 1u);
  const Report rep = compare_bounded(spline, options, r.vertices, "behind the camera");
  EXPECT_TRUE(rep.passed()) << rep.first_failure;
}

// Every course track, read as the three bases every track allows, in every mode.
TEST_F(SubdividerTest, every_course_track_in_every_mode) {
  const fs::path folder = fs::path(VKS_USC_TRACKS) / "splines";
  if (!fs::is_directory(folder)) {
    if (running_in_ci()) FAIL() << "CI=true and no course tracks at " << folder;
    GTEST_SKIP() << "no course tracks at " << folder;
  }
  Report per_mode[4];
  std::size_t tracks = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".sp") continue;
    const Track track = load_track(entry.path());
    ++tracks;
    for (const Curve& c : track.curves) {
      const gpu::ResidentCurve curve(context(), c.points);
      double extent = 0.0;
      for (const Vec3& p : c.points) extent = std::max(extent, norm(p - c.points[0]));
      for (BasisType basis : {BasisType::CatmullRom, BasisType::BSpline, BasisType::Natural}) {
        const CurveSpec spec{basis, kDefaultTension, false};
        if (point_count_error(basis, c.points.size(), false)) continue;
        const Spline spline(c.points, spec);
        const std::string label =
            entry.path().filename().string() + " " + std::string(basis_name(basis));
        for (int m = 0; m < 4; ++m) {
          SubdivisionOptions options;
          options.mode = static_cast<SubdivisionMode>(m);
          options.length = 0.02 * std::max(extent, 1.0);
          options.tolerance = 1e-3 * std::max(extent, 1.0);
          if (options.mode == SubdivisionMode::ScreenFlatness) {
            options.tolerance = 0.5;
            options.screen = perspective_camera(3.0 * std::max(extent, 1.0), 1920, 1080);
            options.screen.fallback_tolerance = 1e-3 * std::max(extent, 1.0);
          }
          const RunResult r = run_gpu(subdivider(), curve, spec, options);
          const Report rep = options.mode == SubdivisionMode::Recursive
                                 ? compare_recursive(spline, options, r.vertices, r.summary, label)
                                 : compare_bounded(spline, options, r.vertices, label);
          EXPECT_TRUE(rep.passed()) << rep.first_failure;
          per_mode[m].merge(rep);
        }
      }
    }
  }
  EXPECT_GE(tracks, 14u);
  const char* names[] = {"recursive", "max-length", "flatness", "screen"};
  for (int m = 0; m < 4; ++m) {
    std::cout << "[ tracks   ] " << names[m] << ": " << per_mode[m].summary() << "\n";
    RecordProperty(names[m], per_mode[m].summary());
    if (static_cast<SubdivisionMode>(m) != SubdivisionMode::Recursive) {
      EXPECT_LE(per_mode[m].ambiguous, ambiguity_cap(per_mode[m].expected_ambiguous))
          << names[m] << ": " << per_mode[m].summary();
    }
  }
}

// ---------------------------------------------------------------------------------------
// Manual figures (docs/SUBDIVISION.md):
//   gpu_tests --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_*subdivi*'

// The worst distance between the curve (32 samples a line) and its chords.
double max_deviation(const Subdivision& s, const ReferenceEvaluator& ref, bool closed) {
  double worst = 0.0;
  const auto& v = s.vertices;
  for (std::size_t i = 0; i + (closed ? 0 : 1) < v.size(); ++i) {
    const bool same = i + 1 < v.size() && v[i + 1].segment == v[i].segment;
    const double u1 = same ? v[i + 1].u : 1.0;
    const Vec3 b = ref.at(v[i].segment, u1).position;
    for (int j = 1; j < 32; ++j) {
      const Vec3 q = ref.at(v[i].segment, v[i].u + (u1 - v[i].u) * j / 32.0).position;
      worst = std::max(worst, distance_to_chord(q, v[i].position, b));
    }
  }
  return worst;
}

// The largest parameter (length or tolerance) on a fine geometric grid whose subdivision
// stays within `target` of the curve, and that subdivision.
struct Tuned {
  double parameter = 0.0;
  Subdivision result;
  double deviation = 0.0;
};
Tuned tune(const ReferenceEvaluator& ref, SubdivisionMode mode, double start, double target) {
  Tuned out;
  for (double p = start; p > start * 1e-4; p /= 1.02) {
    SubdivisionOptions options;
    options.mode = mode;
    options.length = p;
    options.tolerance = p;
    Subdivision s = subdivide(ref, false, options);
    const double d = max_deviation(s, ref, false);
    if (d <= target) {
      out.parameter = p;
      out.result = std::move(s);
      out.deviation = d;
      return out;
    }
  }
  return out;
}

Track good_ride() {
  return load_track(fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp");
}

TEST_F(SubdividerTest, DISABLED_vertex_counts_of_the_modes_for_the_same_deviation_on_good_ride) {
  if (!fs::exists(fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp")) GTEST_SKIP();
  const Track track = good_ride();
  const Spline spline(track.curves[0].points, {BasisType::CatmullRom, 0.5, false});
  const ReferenceEvaluator ref(spline);
  for (double target : {0.05, 0.01, 0.001}) {
    SubdivisionOptions wang;
    wang.mode = SubdivisionMode::Flatness;
    wang.tolerance = target;
    const Subdivision nominal = subdivide(ref, false, wang);
    const Tuned flat = tune(ref, SubdivisionMode::Flatness, 10.0 * target, target);
    const Tuned length = tune(ref, SubdivisionMode::MaxLength, 5.0, target);
    const Tuned recursive = tune(ref, SubdivisionMode::Recursive, 5.0, target);
    std::printf("[ quality  ] deviation <= %g on goodRide (%zu segments):\n", target,
                ref.segment_count());
    std::printf("[ quality  ]   flatness T = %-9g %7zu vertices (measured %.3g)\n", target,
                nominal.vertices.size(), max_deviation(nominal, ref, false));
    std::printf("[ quality  ]   flatness T = %-9.4g %7zu vertices (measured %.3g), tuned\n",
                flat.parameter, flat.result.vertices.size(), flat.deviation);
    std::printf("[ quality  ]   max-length L = %-7.4g %7zu vertices (measured %.3g), tuned\n",
                length.parameter, length.result.vertices.size(), length.deviation);
    std::printf("[ quality  ]   recursive L = %-8.4g %7zu vertices (measured %.3g), tuned\n",
                recursive.parameter, recursive.result.vertices.size(), recursive.deviation);
  }
}

// goodRide's points repeated along x with a small perturbation: ~1e5 Catmull-Rom segments.
std::vector<Vec3> long_good_ride(std::size_t segments) {
  const std::vector<Vec3> base = good_ride().curves[0].points;
  double span = 0.0;
  for (const Vec3& p : base) span = std::max(span, p.x - base[0].x);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < segments + 3; ++i) {
    const std::size_t copy = i / base.size();
    const Vec3 offset(static_cast<double>(copy) * (span + 2.0), 0.0, 0.0);
    points.push_back(base[i % base.size()] + offset + Vec3(jitter(rng), jitter(rng), jitter(rng)));
  }
  return points;
}

TEST_F(SubdividerTest, DISABLED_vertices_per_second_on_1e5_segments_of_good_ride) {
  if (!fs::exists(fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp")) GTEST_SKIP();
  const std::vector<Vec3> points = long_good_ride(100000);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const Spline spline(points, spec);
  const ReferenceEvaluator ref(spline);
  const gpu::ResidentCurve curve(context(), points);
  struct Mode {
    const char* name;
    SubdivisionOptions options;
  };
  // The parameters that keep goodRide within 0.01 of its chords (the test above).
  std::vector<Mode> modes(4);
  modes[0] = {"recursive", {}};
  modes[0].options.mode = SubdivisionMode::Recursive;
  modes[0].options.length = 0.19;
  modes[1] = {"max-length", {}};
  modes[1].options.mode = SubdivisionMode::MaxLength;
  modes[1].options.length = 0.18;
  modes[2] = {"flatness", {}};
  modes[2].options.mode = SubdivisionMode::Flatness;
  modes[2].options.tolerance = 0.01;
  modes[3] = {"screen", {}};
  modes[3].options.mode = SubdivisionMode::ScreenFlatness;
  modes[3].options.tolerance = 0.5;
  modes[3].options.screen = perspective_camera(40.0, 1920, 1080);
  modes[3].options.screen.min_w = 0.1;
  {
    // The evaluator on the same curve and machine, for scale: uniform samples, no decisions.
    const gpu::detail::DispatchTiming evaluate = gpu::detail::time_sampling(
        evaluator(), {curve, spec}, 16, gpu::detail::Kernel::Evaluate, 3);
    std::printf("[ speed    ] evaluate   %9llu samples:  GPU %7.2f ms (%6.1f M samples/s)\n",
                static_cast<unsigned long long>(evaluate.samples), evaluate.gpu_ns * 1e-6,
                evaluate.samples_per_second() * 1e-6);
  }
  for (const Mode& mode : modes) {
    if (std::getenv("ONLY") && std::string(std::getenv("ONLY")) != mode.name) continue;
    const gpu::detail::SubdivisionTiming gpu_time =
        gpu::detail::time_subdivision(subdivider(), {curve, spec}, mode.options, 3);
    const auto start = std::chrono::steady_clock::now();
    const Subdivision cpu = subdivide(ref, false, mode.options);
    const double cpu_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "[ speed    ] %-10s %9llu vertices: GPU %7.2f ms (%6.1f M vertices/s, %u submissions, "
        "%.2f ms wall), CPU %8.1f ms (%6.2f M vertices/s)\n",
        mode.name, static_cast<unsigned long long>(gpu_time.vertices), gpu_time.gpu_ns * 1e-6,
        gpu_time.vertices_per_second() * 1e-6, gpu_time.submissions, gpu_time.wall_ns * 1e-6,
        cpu_s * 1e3, static_cast<double>(cpu.vertices.size()) / cpu_s * 1e-6);
    EXPECT_GT(gpu_time.vertices, 0u);
  }
}

}  // namespace
}  // namespace vks::gpu_test

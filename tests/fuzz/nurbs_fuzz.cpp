// Fuzzes the NURBS validation (nurbs_degree_error, weights_error, knots_error,
// periodic_knots_error, nurbs_curve) on (degree, closed, knot form, points, weights, knots)
// decoded from the bytes, then evaluates, splits and refines every curve it accepts.
//
// The encoding (what the seeds in corpus/nurbs follow):
//   byte 0: degree + 1 (mod 10: degrees -1 .. 8, around the valid 1 .. kMaxNurbsDegree)
//   byte 1: bit 0 closed, bits 1-2 the KnotForm (Explicit, Clamped, Uniform, Periodic),
//           bit 3 weights given
//   byte 2: the point count n (mod 40); byte 3: the knot count (mod 48)
//   then n points (x, y, z), n weights if given, and the knots, each value one byte v: below
//   0xF0 it reads as (v - 120) / 8 (a grid, so that repeated knots and equal weights are
//   common); 0xF0 is followed by 8 raw bytes (any double); 0xF1 .. 0xFF are the boundary
//   values of kSpecial (the largest doubles, the smallest, zeros, infinities, NaN), which
//   random raw bytes would seldom give.
// A missing byte reads as 0.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "fuzz_support.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/track.hpp"

namespace {

using namespace vks;

using Limits = std::numeric_limits<double>;
// clang-format off
constexpr double kSpecial[15] = {
    0.0, -0.0,                                                           // zeros
    Limits::max(), -Limits::max(), 1e308, -1e308,                        // the largest
    Limits::max() / 2, -Limits::max() / 2,                               // their sums overflow
    1e-300, Limits::min(), Limits::denorm_min(), -Limits::denorm_min(),  // the smallest
    Limits::infinity(), -Limits::infinity(), Limits::quiet_NaN(),        // not finite
};
// clang-format on

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  double value() {
    const std::uint8_t v = byte();
    if (v < 0xF0) return (static_cast<double>(v) - 120.0) / 8.0;
    if (v > 0xF0) return kSpecial[v - 0xF1];
    std::uint8_t raw[8] = {};
    for (std::uint8_t& b : raw) b = byte();
    double out = 0.0;
    std::memcpy(&out, raw, sizeof out);
    return out;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

bool finite(const Vec4& h) {
  return std::isfinite(h.x) && std::isfinite(h.y) && std::isfinite(h.z) && std::isfinite(h.w);
}

// Points and weights of moderate size: then every position, a convex combination of the
// homogeneous points (de Boor's ratios lie in [0, 1] on a non-empty span), is finite, and so is
// every Bezier control point (a blossom value at arguments inside the span), whatever the knots.
bool moderate(const NurbsCurve& curve) {
  for (const Vec4& h : curve.homogeneous()) {
    if (!(std::abs(h.x) <= 1e6 && std::abs(h.y) <= 1e6 && std::abs(h.z) <= 1e6 && h.w >= 1e-3 &&
          h.w <= 1e3)) {
      return false;
    }
  }
  return true;
}

void exercise(const NurbsCurve& curve) {
  const double lo = curve.t_min();
  const double hi = curve.t_max();
  fuzz::check(lo < hi, "an accepted NURBS has an empty range");
  const bool bounded = moderate(curve);
  const double mid = lo + 0.5 * (hi - lo);
  for (const double t : {lo, mid, hi}) {
    const Vec3 p = curve.position(t);
    if (bounded) {
      fuzz::check(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
                  "an accepted NURBS of moderate points and weights has a non-finite position");
    }
    (void)curve.derivatives(t, 3);
  }
  const std::vector<BezierPiece> pieces = bezier_pieces(curve);
  fuzz::check(pieces.size() == curve.span_count(), "bezier_pieces disagrees with span_count");
  for (const BezierPiece& piece : pieces) {
    fuzz::check(piece.points.size() == static_cast<std::size_t>(curve.degree()) + 1,
                "a Bezier piece without degree + 1 points");
    for (const Vec4& h : piece.points) {
      fuzz::check(!bounded || finite(h),
                  "an accepted NURBS of moderate points and weights has a non-finite Bezier point");
    }
    (void)rational_de_casteljau(piece.points, 0.5);
  }
  try {
    (void)insert_knot(curve, mid, 1);
  } catch (const Error&) {
    // mid may already have multiplicity p
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  NurbsParams params;
  params.degree = static_cast<int>(in.byte() % 10) - 1;
  const std::uint8_t flags = in.byte();
  params.closed = (flags & 1) != 0;
  params.knot_form = static_cast<KnotForm>((flags >> 1) & 3);
  const bool has_weights = (flags & 8) != 0;
  const std::size_t n = in.byte() % 40;
  const std::size_t knot_count = in.byte() % 48;
  std::vector<Vec3> points(n);
  for (Vec3& p : points) {
    p.x = in.value();
    p.y = in.value();
    p.z = in.value();
  }
  if (has_weights) {
    params.weights.resize(n);
    for (double& w : params.weights) w = in.value();
  }
  if (params.knot_form == KnotForm::Explicit) {
    params.knots.resize(knot_count);
    for (double& u : params.knots) u = in.value();
  }

  // The validators alone, within their preconditions.
  const std::optional<std::string> degree_error = nurbs_degree_error(params.degree, n);
  (void)weights_error(params.weights, n);
  if (!degree_error) (void)knots_error(params.degree, n, params.knots);
  if (params.degree >= 1 && params.degree <= kMaxNurbsDegree) {
    (void)periodic_knots_error(params.degree, n, params.knots);
  }

  std::optional<NurbsCurve> curve;
  try {
    curve.emplace(nurbs_curve(params, points));
  } catch (const Error&) {
    return 0;  // a refusal
  }
  fuzz::check(curve->degree() == params.degree, "nurbs_curve changed the degree");
  exercise(*curve);
  return 0;
}

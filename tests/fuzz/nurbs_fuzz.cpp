// Fuzzes the NURBS validation (nurbs_degree_error, weights_error, knots_error,
// periodic_knots_error, nurbs_curve) on (degree, closed, knot form, points, weights, knots)
// decoded from the bytes, then evaluates, splits and refines every curve it accepts.
//
// The encoding (what the seeds in corpus/nurbs follow):
//   byte 0: degree + 1 (mod 10: degrees -1 .. 8, around the valid 1 .. kMaxNurbsDegree)
//   byte 1: bit 0 closed, bits 1-2 the KnotForm (Explicit, Clamped, Uniform, Periodic),
//           bit 3 weights given
//   byte 2: the point count n (mod 40); byte 3: the knot count (mod 48)
//   then n points (x, y, z), n weights if given, and the knots, each value one byte v below
//   0xF0, read as (v - 120) / 8 (a grid, so that repeated knots and equal weights are
//   common), or 0xF0 followed by 8 raw bytes (any double: NaN, infinities, subnormals).
// A missing byte reads as 0.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "fuzz_support.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/track.hpp"

namespace {

using namespace vks;

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  double value() {
    const std::uint8_t v = byte();
    if (v < 0xF0) return (static_cast<double>(v) - 120.0) / 8.0;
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

void exercise(const NurbsCurve& curve) {
  const double lo = curve.t_min();
  const double hi = curve.t_max();
  fuzz::check(lo < hi, "an accepted NURBS has an empty range");
  const double mid = lo + 0.5 * (hi - lo);
  for (const double t : {lo, mid, hi}) {
    (void)curve.position(t);
    (void)curve.derivatives(t, 3);
  }
  const std::vector<BezierPiece> pieces = bezier_pieces(curve);
  fuzz::check(pieces.size() == curve.span_count(), "bezier_pieces disagrees with span_count");
  for (const BezierPiece& piece : pieces) {
    fuzz::check(piece.points.size() == static_cast<std::size_t>(curve.degree()) + 1,
                "a Bezier piece without degree + 1 points");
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

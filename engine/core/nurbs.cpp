#include "vkspline/core/nurbs.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "vkspline/core/error.hpp"

namespace vks {
namespace {

constexpr std::size_t kMaxPoints = static_cast<std::size_t>(kMaxNurbsDegree) + 1;
// The p + 1 local control points of one span (homogeneous), on the stack.
using Local = std::array<Vec4, kMaxPoints>;

// The shortest text that reads back as the same double ("0.5", "nan", "-inf").
std::string number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return ec == std::errc() ? std::string(buffer.data(), end) : std::string("?");
}

std::string indexed(std::string_view what, std::size_t i) {
  return std::string(what) + "[" + std::to_string(i) + "]";
}

std::size_t as_size(int value) {
  return static_cast<std::size_t>(value);
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Vec3 project(const Vec4& h) {
  return Vec3(h) / h.w;
}

// de Boor's triangle on the local points of span k (de Boor, "On calculating with B-splines",
// 1972), generalised to the blossom: level s (1-based) uses the argument x(s), so equal arguments
// give the curve point and (a, .., a, b, .., b) a Bezier control point. `shift` r evaluates the
// r-th derivative curve, whose knot vector is U without its first r knots and whose degree is p -
// r: its local points d[0 .. p-r] belong to the global indices k-p .. k-r.
//   alpha = (x - u_(k-p+j+r)) / (u_(k+j+1-s) - u_(k-p+j+r)),  d_j = (1 - alpha) d_j-1 + alpha d_j
// The denominator spans [u_k, u_k+1], non-empty, so it never vanishes.
template <typename Arguments>
Vec4 de_boor(Local& d, int degree, int shift, std::span<const double> u, std::size_t k,
             const Arguments& x) {
  const int q = degree - shift;
  for (int s = 1; s <= q; ++s) {
    const double arg = x(s);
    for (int j = q; j >= s; --j) {
      const double lo = u[k - as_size(degree) + as_size(j + shift)];
      const double hi = u[k + as_size(j + 1 - s)];
      const double alpha = (arg - lo) / (hi - lo);
      d[as_size(j)] = (1.0 - alpha) * d[as_size(j - 1)] + alpha * d[as_size(j)];
    }
  }
  return d[as_size(q)];
}

Local local_points(std::span<const Vec4> pw, int degree, std::size_t k) {
  Local d{};
  for (std::size_t j = 0; j <= as_size(degree); ++j) d[j] = pw[k - as_size(degree) + j];
  return d;
}

// The quotient rule for C = A / w (P&T eq. 4.8, Algorithm A4.2):
//   C^(k) = (A^(k) - sum_(i=1..k) binom(k, i) w^(i) C^(k-i)) / w.
// h holds A^(k), w^(k); entries past its end are zero (a polynomial of lower degree).
std::vector<Vec3> quotient_rule(std::span<const Vec4> h, int order) {
  std::vector<Vec3> c(as_size(order) + 1, Vec3(0.0));
  const double w = h[0].w;
  std::vector<double> binom(as_size(order) + 1, 0.0);  // row k of Pascal's triangle
  for (int k = 0; k <= order; ++k) {
    for (int i = k; i >= 1; --i) binom[as_size(i)] += binom[as_size(i - 1)];
    binom[0] = 1.0;
    Vec3 v = as_size(k) < h.size() ? Vec3(h[as_size(k)]) : Vec3(0.0);
    const int top = std::min(k, static_cast<int>(h.size()) - 1);
    for (int i = 1; i <= top; ++i) {
      v -= binom[as_size(i)] * h[as_size(i)].w * c[as_size(k - i)];
    }
    c[as_size(k)] = v / w;
  }
  return c;
}

std::size_t multiplicity(std::span<const double> knots, double t) {
  const auto range = std::equal_range(knots.begin(), knots.end(), t);
  return static_cast<std::size_t>(range.second - range.first);
}

std::optional<std::string> knot_values_error(std::span<const double> knots) {
  for (std::size_t i = 0; i < knots.size(); ++i) {
    if (!std::isfinite(knots[i])) {
      return indexed("knots", i) + " is not finite (" + number(knots[i]) + ")";
    }
    if (i > 0 && knots[i] < knots[i - 1]) {
      return indexed("knots", i) + " = " + number(knots[i]) + " is smaller than " +
             indexed("knots", i - 1) + " = " + number(knots[i - 1]) + ": knots must not decrease";
    }
  }
  // Every ratio of the evaluation divides by a difference of knots: one that overflows makes
  // them 0 or NaN, a curve that is NaN at its end. Non-decreasing, the widest is the last less
  // the first.
  if (!knots.empty() && !std::isfinite(knots.back() - knots.front())) {
    return indexed("knots", 0) + " = " + number(knots.front()) + " and " +
           indexed("knots", knots.size() - 1) + " = " + number(knots.back()) +
           " differ by more than the largest double: the knot differences the curve divides by "
           "would overflow";
  }
  return std::nullopt;
}

// The open knot vector of make_periodic_nurbs for p and the closed curve's knots tau_0 .. tau_n:
//   u_(p+i) = tau_(i mod n) + T floor(i / n) for i = -p .. n + p,
// which repeats with period T = tau_n - tau_0, so that with the wrapped points N_i+n(t + T) =
// N_i(t) and the curve is periodic. Rounding in tau +- T could break the order by an ulp where
// knots repeat at the seam; the running min/max restores it.
std::vector<double> periodic_knot_vector(std::size_t p, std::span<const double> knots) {
  const std::size_t n = knots.size() - 1;
  const double period = knots[n] - knots[0];
  std::vector<double> u(n + 2 * p + 1);
  for (std::size_t i = 0; i <= n; ++i) u[p + i] = knots[i];
  for (std::size_t j = 1; j <= p; ++j) {
    const std::size_t back = (j - 1) / n + 1;  // periods to step back
    const std::size_t index = back * n - j;    // tau index in [0, n)
    u[p - j] = std::min(knots[index] - static_cast<double>(back) * period, u[p - j + 1]);
    const std::size_t ahead = j / n;
    u[p + n + j] =
        std::max(knots[j % n] + static_cast<double>(ahead + 1) * period, u[p + n + j - 1]);
  }
  return u;
}

}  // namespace

// ---- Validation ---------------------------------------------------------------------------

std::optional<std::string> nurbs_degree_error(int degree, std::size_t point_count) {
  if (degree < 1) return "the degree must be at least 1, got " + std::to_string(degree);
  if (degree > kMaxNurbsDegree) {
    return "the degree must be at most " + std::to_string(kMaxNurbsDegree) + ", got " +
           std::to_string(degree);
  }
  if (point_count < as_size(degree) + 1) {
    return "degree " + std::to_string(degree) + " needs at least " + std::to_string(degree + 1) +
           " control points, got " + std::to_string(point_count);
  }
  return std::nullopt;
}

std::optional<std::string> weights_error(std::span<const double> weights, std::size_t point_count) {
  if (weights.size() != point_count) {
    return "expected one weight per control point (" + std::to_string(point_count) + "), got " +
           std::to_string(weights.size());
  }
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i])) {
      return indexed("weights", i) + " is not finite (" + number(weights[i]) + ")";
    }
    if (weights[i] <= 0.0) {
      return indexed("weights", i) + " = " + number(weights[i]) + " must be positive";
    }
  }
  return std::nullopt;
}

std::optional<std::string> knots_error(int degree, std::size_t point_count,
                                       std::span<const double> knots) {
  const std::size_t p = as_size(degree);
  const std::size_t n = point_count;
  if (knots.size() != n + p + 1) {
    return "a degree-" + std::to_string(degree) + " curve with " + std::to_string(n) +
           " control points needs " + std::to_string(n + p + 1) + " knots (n + p + 1), got " +
           std::to_string(knots.size());
  }
  if (auto error = knot_values_error(knots)) return error;
  const double lo = knots[p];
  const double hi = knots[n];
  if (!(lo < hi)) {
    return "the parameter range [" + indexed("knots", p) + ", " + indexed("knots", n) + "] = [" +
           number(lo) + ", " + number(hi) + "] is empty: the curve has no span";
  }
  for (std::size_t i = 0; i < knots.size();) {
    std::size_t j = i;
    while (j < knots.size() && knots[j] == knots[i]) ++j;
    const std::size_t count = j - i;
    const std::string where = "knot " + number(knots[i]) + " appears " + std::to_string(count) +
                              " times (" + indexed("knots", i) + " .. " + indexed("knots", j - 1) +
                              ")";
    if (count > p + 1) {
      return where + "; a degree-" + std::to_string(degree) + " curve allows at most " +
             std::to_string(p + 1) + " (p + 1)";
    }
    if (count > p && knots[i] > lo && knots[i] < hi) {
      return where + " inside the range (" + number(lo) + ", " + number(hi) + "); a degree-" +
             std::to_string(degree) + " curve allows at most " + std::to_string(p) +
             " there: more breaks the curve apart";
    }
    i = j;
  }
  return std::nullopt;
}

std::optional<std::string> periodic_knots_error(int degree, std::size_t point_count,
                                                std::span<const double> knots) {
  const std::size_t n = point_count;
  if (knots.size() != n + 1) {
    return "a closed curve with " + std::to_string(n) + " control points needs " +
           std::to_string(n + 1) + " knots (one per span end around the loop), got " +
           std::to_string(knots.size());
  }
  if (auto error = knot_values_error(knots)) return error;
  if (!(knots.front() < knots.back())) {
    return "the knots span no period: " + indexed("knots", 0) + " = " + indexed("knots", n) +
           " = " + number(knots.front());
  }
  // Around the loop tau_n is tau_0 again: the seam's multiplicity is the first run's length
  // plus the last run's, less the one knot they share.
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // (first index, length)
  for (std::size_t i = 0; i < knots.size();) {
    std::size_t j = i;
    while (j < knots.size() && knots[j] == knots[i]) ++j;
    runs.emplace_back(i, j - i);
    i = j;
  }
  const std::size_t p = as_size(degree);
  for (std::size_t r = 0; r + 1 < runs.size(); ++r) {
    const bool seam = r == 0;
    const std::size_t count = seam ? runs.front().second + runs.back().second - 1 : runs[r].second;
    if (count > p) {
      return "knot " + number(knots[runs[r].first]) + " appears " + std::to_string(count) +
             " times around the loop" + (seam ? " (at the seam, counting both ends)" : "") +
             "; a degree-" + std::to_string(degree) + " closed curve allows at most " +
             std::to_string(p) + ": more breaks the curve apart";
    }
  }
  // The curve's own knot vector extends the loop by p knots each side, a period or more away;
  // its differences must not overflow either (knot_values_error). Only for a valid degree,
  // which make_periodic_nurbs checks first.
  if (degree >= 1 && degree <= kMaxNurbsDegree) {
    const std::vector<double> u = periodic_knot_vector(p, knots);
    if (!std::isfinite(u.back() - u.front())) {
      return "the period " + indexed("knots", n) + " - " + indexed("knots", 0) + " = " +
             number(knots.back() - knots.front()) +
             " is too large: the curve extends its knots by " + std::to_string(p) +
             " beyond each end of the loop (tau +- the period), and those " +
             "span more than the largest double";
    }
  }
  return std::nullopt;
}

// ---- Knot vectors -------------------------------------------------------------------------

std::vector<double> clamped_knots(int degree, std::size_t point_count) {
  const std::size_t p = as_size(degree);
  std::vector<double> u(point_count + p + 1);
  const double last = static_cast<double>(point_count - p);
  for (std::size_t i = 0; i < u.size(); ++i) {
    u[i] = i <= p ? 0.0 : std::min(static_cast<double>(i - p), last);
  }
  return u;
}

std::vector<double> uniform_knots(int degree, std::size_t point_count) {
  std::vector<double> u(point_count + as_size(degree) + 1);
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = static_cast<double>(i) - degree;
  return u;
}

// ---- The curve ----------------------------------------------------------------------------

NurbsCurve::NurbsCurve(int degree, std::vector<Vec3> points, std::vector<double> weights,
                       std::vector<double> knots)
    : degree_(degree),
      points_(std::move(points)),
      weights_(std::move(weights)),
      knots_(std::move(knots)) {
  if (weights_.empty()) weights_.assign(points_.size(), 1.0);
  if (auto error = nurbs_degree_error(degree_, points_.size())) throw SplineError(*error);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!finite(points_[i])) {
      throw SplineError(indexed("points", i) + " has a non-finite coordinate");
    }
  }
  if (auto error = weights_error(weights_, points_.size())) throw SplineError(*error);
  homogeneous_.resize(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    homogeneous_[i] = Vec4(weights_[i] * points_[i], weights_[i]);
    // w P can overflow where P and w are both huge.
    if (!finite(Vec3(homogeneous_[i]))) {
      throw SplineError(indexed("points", i) + " times its weight is not finite");
    }
  }
  validate_and_finish();
}

NurbsCurve NurbsCurve::from_homogeneous(int degree, std::vector<Vec4> points,
                                        std::vector<double> knots) {
  NurbsCurve curve;
  curve.degree_ = degree;
  curve.knots_ = std::move(knots);
  if (auto error = nurbs_degree_error(degree, points.size())) throw SplineError(*error);
  curve.weights_.resize(points.size());
  curve.points_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) curve.weights_[i] = points[i].w;
  if (auto error = weights_error(curve.weights_, points.size())) throw SplineError(*error);
  for (std::size_t i = 0; i < points.size(); ++i) {
    curve.points_[i] = project(points[i]);
    if (!finite(Vec3(points[i])) || !finite(curve.points_[i])) {
      throw SplineError(indexed("points", i) + " has a non-finite coordinate");
    }
  }
  curve.homogeneous_ = std::move(points);
  curve.validate_and_finish();
  return curve;
}

void NurbsCurve::validate_and_finish() {
  if (auto error = knots_error(degree_, points_.size(), knots_)) throw SplineError(*error);
  rational_ = std::any_of(weights_.begin(), weights_.end(),
                          [&](double w) { return w != weights_.front(); });
}

std::size_t NurbsCurve::span_count() const {
  std::size_t count = 0;
  for (std::size_t k = as_size(degree_); k < points_.size(); ++k) {
    if (knots_[k] < knots_[k + 1]) ++count;
  }
  return count;
}

Vec3 NurbsCurve::position(double t) const {
  if (std::isnan(t)) throw_bad_input("the NURBS parameter is NaN");
  t = std::clamp(t, t_min(), t_max());
  const std::size_t k = find_span(degree_, knots_, t);
  Local d = local_points(homogeneous_, degree_, k);
  return project(de_boor(d, degree_, 0, knots_, k, [t](int) { return t; }));
}

std::vector<Vec3> NurbsCurve::derivatives(double t, int order) const {
  if (std::isnan(t)) throw_bad_input("the NURBS parameter is NaN");
  if (order < 0) throw_bad_input("the derivative order must not be negative");
  t = std::clamp(t, t_min(), t_max());
  const std::size_t k = find_span(degree_, knots_, t);
  const std::size_t p = as_size(degree_);
  // The r-th derivative of the homogeneous B-spline is a B-spline of degree p - r whose
  // control points are scaled differences (P&T section 3.3, eq. 3.8):
  //   Q^(r)_i = (p - r + 1) (Q^(r-1)_i+1 - Q^(r-1)_i) / (u_i+p+1 - u_i+r).
  // Only the span's local points matter; locally d[j] stands for global index k - p + j.
  const int highest = std::min(order, degree_);
  std::vector<Vec4> h(as_size(highest) + 1);
  Local d = local_points(homogeneous_, degree_, k);
  for (int r = 0; r <= highest; ++r) {
    Local work = d;
    h[as_size(r)] = de_boor(work, degree_, r, knots_, k, [t](int) { return t; });
    const std::size_t q = p - as_size(r);  // the derivative curve's degree
    for (std::size_t j = 0; j < q; ++j) {
      const double span = knots_[k + j + 1] - knots_[k - p + j + as_size(r) + 1];
      d[j] = static_cast<double>(q) * (d[j + 1] - d[j]) / span;
    }
  }
  return quotient_rule(h, order);
}

CurvePoint NurbsCurve::at(double t) const {
  const std::vector<Vec3> c = derivatives(t, 2);
  return {c[0], c[1], c[2]};
}

NurbsCurve make_periodic_nurbs(int degree, std::vector<Vec3> points, std::vector<double> weights,
                               std::vector<double> knots) {
  const std::size_t n = points.size();
  if (n < 3) {
    throw SplineError("a closed curve needs at least 3 control points, got " + std::to_string(n));
  }
  if (auto error = nurbs_degree_error(degree, n + as_size(std::max(degree, 0)))) {
    throw SplineError(*error);
  }
  if (weights.empty()) weights.assign(n, 1.0);
  if (auto error = weights_error(weights, n)) throw SplineError(*error);
  if (knots.empty()) {
    knots.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) knots[i] = static_cast<double>(i);
  }
  if (auto error = periodic_knots_error(degree, n, knots)) throw SplineError(*error);

  const std::size_t p = as_size(degree);
  std::vector<double> u = periodic_knot_vector(p, knots);
  std::vector<Vec3> wrapped(n + p);
  std::vector<double> wrapped_weights(n + p);
  for (std::size_t i = 0; i < n + p; ++i) {
    wrapped[i] = points[i % n];
    wrapped_weights[i] = weights[i % n];
  }
  return NurbsCurve(degree, std::move(wrapped), std::move(wrapped_weights), std::move(u));
}

// ---- Basis functions ----------------------------------------------------------------------

std::size_t find_span(int degree, std::span<const double> knots, double t) {
  const std::size_t p = as_size(degree);
  const std::size_t n = knots.size() - p - 1;
  t = std::clamp(t, knots[p], knots[n]);
  // The last k in [p, n-1] with u_k <= t; at t = u_n that is a span ending at u_n, possibly
  // empty when u_n repeats, so step back to the last non-empty one.
  const auto first = knots.begin() + static_cast<std::ptrdiff_t>(p);
  const auto last = knots.begin() + static_cast<std::ptrdiff_t>(n);
  std::size_t k = static_cast<std::size_t>(std::upper_bound(first, last, t) - knots.begin()) - 1;
  while (k > p && !(knots[k] < knots[k + 1])) --k;
  return k;
}

std::vector<double> basis_functions(int degree, std::span<const double> knots, std::size_t k,
                                    double t) {
  // Level q holds N_(k-q+j),q for j = 0..q, from level q-1 by Cox-de Boor (P&T eq. 2.5):
  //   N_i,q = (t - u_i) / (u_i+q - u_i) N_i,q-1 + (u_i+q+1 - t) / (u_i+q+1 - u_i+1) N_i+1,q-1.
  // On a non-empty span k no denominator that multiplies a non-zero N vanishes.
  std::vector<double> n(as_size(degree) + 1, 0.0);
  n[0] = 1.0;
  for (std::size_t q = 1; q <= as_size(degree); ++q) {
    double carry = 0.0;  // the right-hand term of N_(k-q+j) coming from N_(k-q+j+1),q-1
    for (std::size_t j = 0; j < q; ++j) {
      const std::size_t i = k - q + j + 1;  // N_i,q-1 = n[j]
      const double left = knots[i + q] - t;
      const double right = t - knots[i];
      const double share = n[j] / (knots[i + q] - knots[i]);
      n[j] = carry + left * share;
      carry = right * share;
    }
    n[q] = carry;
  }
  return n;
}

// ---- Knot insertion and Bezier pieces ------------------------------------------------------

NurbsCurve insert_knot(const NurbsCurve& curve, double t, int times) {
  if (!std::isfinite(t)) throw SplineError("the knot to insert is not finite (" + number(t) + ")");
  if (times < 0) throw SplineError("cannot insert a knot " + std::to_string(times) + " times");
  if (t < curve.t_min() || t > curve.t_max()) {
    throw SplineError("cannot insert knot " + number(t) + " outside the curve's range [" +
                      number(curve.t_min()) + ", " + number(curve.t_max()) + "]");
  }
  const int p = curve.degree();
  const std::size_t s = multiplicity(curve.knots(), t);
  if (s + as_size(times) > as_size(p)) {
    throw SplineError("inserting knot " + number(t) + " " + std::to_string(times) +
                      " times would raise its multiplicity from " + std::to_string(s) + " to " +
                      std::to_string(s + as_size(times)) + "; a degree-" + std::to_string(p) +
                      " curve allows at most " + std::to_string(p));
  }
  std::vector<Vec4> pw(curve.homogeneous().begin(), curve.homogeneous().end());
  std::vector<double> u(curve.knots().begin(), curve.knots().end());
  for (int r = 0; r < times; ++r) {
    // Boehm: with u_k <= t <= u_k+1 on a non-empty span k, the new points are
    //   Q_i = alpha_i P_i + (1 - alpha_i) P_i-1,  alpha_i = (t - u_i) / (u_i+p - u_i)
    // for k-p+1 <= i <= k, P_i below and P_i-1 above; t goes in after u_k.
    const std::size_t k = find_span(p, u, t);
    std::vector<Vec4> q(pw.size() + 1);
    for (std::size_t i = 0; i <= k - as_size(p); ++i) q[i] = pw[i];
    for (std::size_t i = k - as_size(p) + 1; i <= k; ++i) {
      const double alpha = (t - u[i]) / (u[i + as_size(p)] - u[i]);
      q[i] = alpha * pw[i] + (1.0 - alpha) * pw[i - 1];
    }
    for (std::size_t i = k + 1; i < q.size(); ++i) q[i] = pw[i - 1];
    u.insert(u.begin() + static_cast<std::ptrdiff_t>(k + 1), t);
    pw = std::move(q);
  }
  if (!curve.rational()) {
    // Keep a polynomial curve polynomial: its weights are all w, and convex combinations of
    // equal values can round by an ulp.
    const double w = curve.weights().front();
    for (Vec4& point : pw) point.w = w;
  }
  return NurbsCurve::from_homogeneous(p, std::move(pw), std::move(u));
}

std::vector<BezierPiece> bezier_pieces(const NurbsCurve& curve) {
  const int p = curve.degree();
  const std::span<const double> u = curve.knots();
  // A polynomial curve is split on its Cartesian points with w = 1 exactly, so that its
  // pieces stay exactly polynomial (cubic_segment relies on it).
  std::vector<Vec4> source(curve.homogeneous().begin(), curve.homogeneous().end());
  if (!curve.rational()) {
    for (std::size_t i = 0; i < source.size(); ++i) source[i] = Vec4(curve.points()[i], 1.0);
  }
  std::vector<BezierPiece> pieces;
  pieces.reserve(curve.span_count());
  for (std::size_t k = as_size(p); k < curve.point_count(); ++k) {
    if (!(u[k] < u[k + 1])) continue;
    BezierPiece piece{u[k], u[k + 1], std::vector<Vec4>(as_size(p) + 1)};
    const Local d = local_points(source, p, k);
    for (int j = 0; j <= p; ++j) {
      // The blossom f(t0^(p-j), t1^j): de Boor's triangle with t0 at its first p - j levels
      // and t1 at the rest (any order gives the same value: the blossom is symmetric).
      Local work = d;
      piece.points[as_size(j)] = de_boor(
          work, p, 0, u, k, [&, j](int level) { return level <= p - j ? piece.t0 : piece.t1; });
    }
    if (!curve.rational()) {
      for (Vec4& point : piece.points) point.w = 1.0;
    }
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

Segment cubic_segment(const BezierPiece& piece) {
  if (piece.points.size() != 4) {
    throw SplineError("a Segment needs a cubic piece, this one has degree " +
                      std::to_string(static_cast<long>(piece.points.size()) - 1));
  }
  for (std::size_t i = 0; i < 4; ++i) {
    if (piece.points[i].w != 1.0) {
      throw SplineError("the piece is rational (" + indexed("weights", i) + " = " +
                        number(piece.points[i].w) +
                        "): evaluate it with rational_de_casteljau, not as a Segment");
    }
  }
  return {Vec3(piece.points[0]), Vec3(piece.points[1]), Vec3(piece.points[2]),
          Vec3(piece.points[3])};
}

std::vector<Vec3> rational_bezier_derivatives(std::span<const Vec4> points, double u, int order) {
  if (points.empty()) throw_bad_input("a Bezier curve needs at least one point");
  if (order < 0) throw_bad_input("the derivative order must not be negative");
  const int degree = static_cast<int>(points.size()) - 1;
  const int highest = std::min(order, degree);
  // The r-th derivative of a degree-q Bezier curve is q!/(q-r)! times the degree-(q-r) Bezier
  // curve of the r-th forward differences (the hodograph of a Bezier curve, P&T chapter 1; Farin,
  // "Curves and Surfaces for CAGD", section 5.3); each is evaluated by de Casteljau.
  std::vector<Vec4> diff(points.begin(), points.end());
  std::vector<Vec4> h(as_size(highest) + 1);
  double factor = 1.0;
  for (int r = 0; r <= highest; ++r) {
    const std::size_t q = as_size(degree - r);
    std::vector<Vec4> work(diff.begin(), diff.begin() + static_cast<std::ptrdiff_t>(q + 1));
    for (std::size_t level = 1; level <= q; ++level) {
      for (std::size_t j = 0; j + level <= q; ++j) work[j] = (1.0 - u) * work[j] + u * work[j + 1];
    }
    h[as_size(r)] = factor * work[0];
    for (std::size_t j = 0; j < q; ++j) diff[j] = diff[j + 1] - diff[j];
    factor *= static_cast<double>(q);
  }
  return quotient_rule(h, order);
}

CurvePoint rational_de_casteljau(std::span<const Vec4> points, double u) {
  const std::vector<Vec3> c = rational_bezier_derivatives(points, u, 2);
  return {c[0], c[1], c[2]};
}

std::vector<BezierPiece> polynomial_pieces(std::span<const Segment> segments) {
  std::vector<BezierPiece> out(segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    out[k].t0 = static_cast<double>(k);
    out[k].t1 = static_cast<double>(k + 1);
    out[k].points.reserve(4);
    for (int j = 0; j < 4; ++j) out[k].points.push_back(Vec4(segments[k][j], 1.0));
  }
  return out;
}

}  // namespace vks

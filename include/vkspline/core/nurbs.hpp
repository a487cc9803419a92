// Non-uniform rational B-splines (NURBS) of degree 1 to kMaxNurbsDegree: validation, the
// double-precision reference evaluation (de Boor's algorithm, derivatives of any order), knot
// insertion and the exact split into rational Bezier pieces, which is the form the GPU
// evaluates.
//
// A NURBS of degree p with control points P_i, weights w_i > 0 (i = 0 .. n-1) and the
// non-decreasing knot vector U = (u_0, ..., u_{n+p}) is
//
//     C(t) = sum_i N_i,p(t) w_i P_i / sum_i N_i,p(t) w_i,    t in [u_p, u_n],
//
// with the Cox-de Boor basis functions N_i,p (Piegl & Tiller, "The NURBS Book", 2nd ed.,
// eq. 2.5 and 4.1). Every algorithm here runs on the homogeneous points Pw_i = (w_i P_i, w_i),
// where the curve is a polynomial B-spline in four dimensions, and projects at the end
// (P&T section 4.2, "homogeneous coordinates"). Where all weights are equal the curve is a
// polynomial B-spline.
//
// Parameters are the knot values themselves: t runs over [t_min, t_max] = [u_p, u_n], and
// derivatives are with respect to t.
#pragma once

#include <cstddef>
#include <glm/vec4.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vkspline/core/reference.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// A homogeneous control point (x w, y w, z w, w).
using Vec4 = glm::dvec4;

// The highest degree a curve may have (the GPU path sizes its per-piece storage by it).
inline constexpr int kMaxNurbsDegree = 7;

// ---- Validation ---------------------------------------------------------------------------
// Each returns why the input cannot form a curve, or nullopt when it can. NurbsCurve's
// constructor throws SplineError with the same message; the track loader reports it with the
// file and line. Indices in messages are 0-based: "knots[4]".

// The degree must be 1 .. kMaxNurbsDegree, with at least degree + 1 control points.
std::optional<std::string> nurbs_degree_error(int degree, std::size_t point_count);
// One weight per point, each finite and > 0.
std::optional<std::string> weights_error(std::span<const double> weights, std::size_t point_count);
// An open (non-periodic) knot vector: n + p + 1 finite, non-decreasing values whose range
// [u_p, u_n] is not empty, no value more than p + 1 times and none more than p times inside
// (u_p, u_n) (there the curve would fall apart), the last less the first a finite double (the
// evaluation divides by knot differences). Precondition: the degree is valid.
std::optional<std::string> knots_error(int degree, std::size_t point_count,
                                       std::span<const double> knots);
// The knots of a closed curve of n points (see make_periodic_nurbs): n + 1 finite,
// non-decreasing values tau_0 .. tau_n with tau_n > tau_0, no knot (counting tau_0 and tau_n
// as one, the seam) more than p times, and (for a valid degree) the curve's own knots, the loop's
// extended by p knots each side a period or more away, spanning a finite double.
std::optional<std::string> periodic_knots_error(int degree, std::size_t point_count,
                                                std::span<const double> knots);

// ---- Knot vectors -------------------------------------------------------------------------
// Both have the range [0, n - p], one unit per span, like the uniform bases' global parameter.
// Precondition: nurbs_degree_error(degree, point_count) is nullopt.

// Clamped uniform: p + 1 zeros, 1, 2, ..., n - p - 1, p + 1 copies of n - p. The curve starts
// at P_0 and ends at P_n-1, tangent to the control polygon there.
std::vector<double> clamped_knots(int degree, std::size_t point_count);
// Unclamped uniform: u_i = i - p. For degree 3 this is the uniform cubic B-spline of
// BasisType::BSpline: span [k, k + 1] is that basis's segment k.
std::vector<double> uniform_knots(int degree, std::size_t point_count);

// ---- The curve ----------------------------------------------------------------------------

// A validated NURBS. Immutable; operations return new curves.
class NurbsCurve {
 public:
  // points: P_0 .. P_n-1 (finite); weights: one per point, or empty for all 1; knots: n + p + 1
  // values (knots_error). Throws SplineError naming the first problem found.
  NurbsCurve(int degree, std::vector<Vec3> points, std::vector<double> weights,
             std::vector<double> knots);
  // From homogeneous points (w P, w), kept exactly as given (knot insertion produces these).
  // Throws SplineError as the constructor does (degree, weights w, finite points, knots).
  static NurbsCurve from_homogeneous(int degree, std::vector<Vec4> points,
                                     std::vector<double> knots);

  int degree() const { return degree_; }
  std::size_t point_count() const { return points_.size(); }
  std::span<const Vec3> points() const { return points_; }
  std::span<const double> weights() const { return weights_; }
  std::span<const double> knots() const { return knots_; }
  std::span<const Vec4> homogeneous() const { return homogeneous_; }
  // False when every weight is the same: then C is a polynomial B-spline.
  bool rational() const { return rational_; }

  // The parameter range [u_p, u_n].
  double t_min() const { return knots_[static_cast<std::size_t>(degree_)]; }
  double t_max() const { return knots_[points_.size()]; }
  // The non-empty knot spans in the range: the pieces bezier_pieces() returns.
  std::size_t span_count() const;

  // de Boor's algorithm in homogeneous coordinates, projected. t outside [t_min, t_max] is
  // clamped to it; NaN throws Error(BadInput).
  Vec3 position(double t) const;
  // C(t), C'(t), ..., C^(order)(t) with respect to t (order >= 0). Orders above the degree are
  // zero for a polynomial curve but not for a rational one: the quotient rule carries on.
  // Throws Error(BadInput) for a NaN t or a negative order.
  std::vector<Vec3> derivatives(double t, int order) const;
  // Position, first and second derivative (zero where the degree is lower); NaN throws
  // Error(BadInput).
  CurvePoint at(double t) const;

 private:
  NurbsCurve() = default;
  void validate_and_finish();

  int degree_ = 0;
  std::vector<Vec3> points_;
  std::vector<double> weights_;
  std::vector<double> knots_;
  std::vector<Vec4> homogeneous_;
  bool rational_ = false;
};

// A closed curve through the points' control polygon, C^(p-1) everywhere including the seam
// (with simple knots): the first p points are wrapped to the end, P_0 .. P_n-1, P_0 .. P_p-1,
// over a knot vector that repeats with period T = tau_n - tau_0. knots: empty for uniform
// (tau_i = i, range [0, n], so span k of a cubic is BasisType::BSpline's closed segment k), or
// n + 1 values tau_0 .. tau_n (periodic_knots_error). weights: one per point, or empty.
// Needs at least 3 points; throws SplineError otherwise or on any invalid input.
NurbsCurve make_periodic_nurbs(int degree, std::vector<Vec3> points,
                               std::vector<double> weights = {}, std::vector<double> knots = {});

// ---- Basis functions ----------------------------------------------------------------------

// The span k of t: p <= k <= n - 1 with u_k <= t < u_k+1, and at t = u_n the last non-empty
// span (P&T A2.1). t is clamped to [u_p, u_n]. Precondition: a valid knot vector for
// knots.size() - p - 1 points.
std::size_t find_span(int degree, std::span<const double> knots, double t);
// The p + 1 basis functions N_k-p,p(t) .. N_k,p(t), the only ones that can be non-zero on
// span k, by the Cox-de Boor recursion arranged as a triangle (P&T A2.2).
std::vector<double> basis_functions(int degree, std::span<const double> knots, std::size_t span,
                                    double t);

// ---- Knot insertion and Bezier pieces ------------------------------------------------------

// The same curve with the knot t inserted `times` times (Boehm's algorithm, P&T section 5.2).
// t must lie in [t_min, t_max] and its multiplicity must stay <= p; throws SplineError
// otherwise.
NurbsCurve insert_knot(const NurbsCurve& curve, double t, int times = 1);

// One span of a curve as a Bezier curve of the curve's degree: for u = (t - t0) / (t1 - t0)
// in [0, 1], C(t) is the rational Bezier curve of `points` at u.
struct BezierPiece {
  double t0 = 0.0;
  double t1 = 0.0;
  // p + 1 homogeneous control points (x w, y w, z w, w). For a polynomial curve w is exactly 1.
  std::vector<Vec4> points;
};

// Every non-empty span of the range as its Bezier piece, in order: the control points that
// inserting every knot of [t_min, t_max] up to multiplicity p would give, computed span by
// span as blossom values f(t0^(p-j), t1^j) (Ramshaw's blossoming; P&T's A5.6 gets the same by knot
// refinement).
std::vector<BezierPiece> bezier_pieces(const NurbsCurve& curve);

// A cubic polynomial piece as the Segment that de_casteljau() evaluates. Throws SplineError
// when the piece is not of degree 3 or is rational (a weight other than 1).
Segment cubic_segment(const BezierPiece& piece);

// Cubic Bezier segments (Spline::bezier, catmull_rom_segments) as pieces: segment k's points
// with weight 1, over t in [k, k + 1]. What the pieces' algorithms (subdivide_pieces, the
// geometry queries) take for a polynomial curve.
std::vector<BezierPiece> polynomial_pieces(std::span<const Segment> segments);

// The rational Bezier curve with homogeneous control points `points` (at least one) at u:
// position and derivatives up to `order` with respect to u (divide the k-th by (t1 - t0)^k
// for the curve's parameter). de Casteljau in four dimensions, then the quotient rule. Throws
// Error(BadInput) for no points or a negative order.
std::vector<Vec3> rational_bezier_derivatives(std::span<const Vec4> points, double u, int order);
// Position, first and second derivative with respect to u (throws as above).
CurvePoint rational_de_casteljau(std::span<const Vec4> points, double u);

}  // namespace vks

// Arc length of a curve given as rational Bezier pieces (bezier_pieces, polynomial_pieces), in
// double: the CPU reference of gpu::ArcLength and the test oracle. docs/ARC_LENGTH.md derives
// everything stated here.
//
// Each piece's length L = integral_0^1 |dC/du| du is summed over panels [a, b] of u by
// n-point Gauss-Legendre. Every panel carries a bound on |L_panel - Q_panel| that IS a bound
// (not an estimate): with t = (u - c) / h (c, h the panel's centre and half-width) the
// integrand f(t) = |N(t)| / W(t)^2, N = W P' - W' P, continues analytically to a disk
// |t| <= A = (rho + 1/rho) / 2 where |f| <= M (a certificate from N's and W's Taylor
// coefficients), and then |L - Q_n| <= 8 M rho^(-2n) / (1 - 1/rho) (Chebyshev coefficients
// on the Bernstein ellipse E_rho, Trefethen ATAP Thm 8.1). Where no rho of a fixed list
// certifies (a cusp), the bound is R1 of the panel's sub-piece (>= sup |dC/dv|, which bounds
// both L and Q). A panel whose bound exceeds tolerance * (b - a) * S (S: the whole piece's
// n-point estimate) is bisected, down to max_depth; panels accepted at the depth limit are
// counted, and their bound still holds.
//
// Even spacing: points at s_i = i D from the start. Open curve: every i with i D < L, then
// the end (s = L) as the last point, so the last spacing is L - (count - 1) D <= D (when
// L is a multiple of D the end is the point i = L / D itself, not repeated). Closed curve:
// every i with i D < L (s = L is the start again). Tie rule: s_i equal to a piece boundary
// S_k is on piece k at u = 0 (pieces own [S_k, S_k+1)); the end of an open curve is on the
// last piece at u = 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// The largest Gauss-Legendre rule the reference takes.
inline constexpr int kMaxGaussPoints = 16;

struct ArcLengthOptions {
  int gauss_points = 8;      // n, 1 .. kMaxGaussPoints
  double tolerance = 1e-10;  // tau: relative bound asked of each piece (> 0)
  int max_depth = 30;        // bisection levels below the piece, 0 .. 40
  // More panels than this in all throws Error(LimitExceeded). A tolerance below what the
  // largest rho can certify (8 * 256^(-2n) relative, 2e-9 for n = 2) bisects every panel to
  // max_depth: raise the tolerance or n.
  std::size_t max_panels = std::size_t{1} << 24;
};

// Gauss-Legendre nodes x_i (ascending, in [-1, 1]) and weights w_i of the n-point rule (n in
// 1 .. kMaxGaussPoints): the roots of P_n by Newton's method from Chebyshev guesses, in
// double. Throws Error(BadInput) for another n.
struct GaussRule {
  std::vector<double> nodes;
  std::vector<double> weights;
};
GaussRule gauss_legendre(int n);

// The bound of one panel [a, b] of a piece (its homogeneous points `panel`, the sub-piece on
// [a, b] in its own parameter v in [0, 1]) for the n-point rule: the disk certificate's
// smallest bound over rho in {1.5, 2, 3, 4, 6, 8, 12, 16, 32, 64, 128, 256}, or (certified = false)
// R1 of the panel. Either way |L - Q_n| <= bound, and the rule on a sub-interval [a, x] is within
// (x - a) / (b - a) * bound of its length.
struct PanelBound {
  double bound = 0.0;
  bool certified = false;  // the disk certificate (false: the R1 fallback)
  double rho = 0.0;        // the rho that gave it (certified)
};
PanelBound gauss_panel_bound(std::span<const Vec4> panel, int n);

// One accepted panel of a piece: u in [a, b], its Gauss sum and its bound.
struct ArcPanel {
  double a = 0.0;
  double b = 1.0;
  double length = 0.0;  // Q_n on [a, b]
  double bound = 0.0;   // >= |L - Q_n| on [a, b]
  bool certified = false;
  std::uint32_t depth = 0;
};

// Where an arc length lies: piece, its parameter u in [0, 1], and the bound on the arc
// length from the start to (piece, u) as the table computes it.
struct ArcLocation {
  std::size_t piece = 0;
  double u = 0.0;
  double s = 0.0;      // the arc length asked for
  double error = 0.0;  // >= |true s(piece, u) - s|: table + partial panel + Newton's stop
};

class PiecesArcLength {
 public:
  // pieces: at least one, each of 2 .. kMaxNurbsDegree + 1 finite homogeneous points with
  // weights > 0 (degrees may differ). Throws SplineError naming the piece otherwise,
  // Error(BadInput) for options outside their ranges and Error(LimitExceeded) past max_panels.
  // Costs O(panels * n * p) evaluations; keeps a copy of the pieces' points.
  PiecesArcLength(std::span<const BezierPiece> pieces, bool closed,
                  const ArcLengthOptions& options = {});

  std::size_t piece_count() const { return points_.size(); }
  bool closed() const { return closed_; }
  const ArcLengthOptions& options() const { return options_; }
  std::span<const Vec4> piece_points(std::size_t k) const { return points_[k]; }

  // The total length (sum of the pieces') and the sum of every panel bound (>= the error of
  // length() less the double rounding of the sums, 2^-50 relative).
  double length() const { return cumulative_.back(); }
  double bound() const { return bound_; }
  double piece_length(std::size_t k) const { return cumulative_[k + 1] - cumulative_[k]; }
  double piece_bound(std::size_t k) const { return piece_bounds_[k]; }
  // S_k: the length of pieces 0 .. k-1 (k = 0 .. piece_count(); S_n = length()).
  std::span<const double> cumulative() const { return cumulative_; }
  std::span<const ArcPanel> panels(std::size_t k) const;
  std::size_t panel_count() const { return panels_.size(); }
  // Panels accepted at max_depth with a bound above the tolerance asked.
  std::size_t depth_limited() const { return depth_limited_; }
  // Panels whose bound is the R1 fallback.
  std::size_t uncertified() const { return uncertified_; }

  // |dC/du| of piece k at u (de Casteljau in four dimensions, then the quotient rule).
  double speed(std::size_t k, double u) const;
  // The arc length from the start of the curve to (k, u), u in [0, 1], with its bound
  // (earlier pieces' and panels' bounds + the partial panel's share). Throws Error(BadInput)
  // for k out of range or u outside [0, 1].
  double arc_length_at(std::size_t k, double u, double* error = nullptr) const;
  // (piece, u) where the arc length is s (clamped to [0, length()]): the piece by the tie rule
  // of the header, the panel by binary search, then Newton on Q[a, x] - r safeguarded by
  // bisection within the panel, at most 60 steps, stopping at |residual| <= 2^-48 length().
  ArcLocation locate(double s) const;

 private:
  void build_piece(std::size_t k, const GaussRule& rule);
  bool closed_ = false;
  ArcLengthOptions options_;
  std::vector<std::vector<Vec4>> points_;
  std::vector<ArcPanel> panels_;
  std::vector<std::size_t> panel_begin_;  // piece k's panels: [begin[k], begin[k+1])
  std::vector<double> panel_prefix_;      // per panel: length of earlier panels of its piece
  std::vector<double> cumulative_;
  std::vector<double> piece_bounds_;
  std::vector<double> bound_prefix_;  // per piece: sum of earlier pieces' bounds
  double bound_ = 0.0;
  std::size_t depth_limited_ = 0;
  std::size_t uncertified_ = 0;
  GaussRule rule_;
};

// One point of an even spacing.
struct SpacedPoint {
  std::size_t index = 0;  // i: s = i D (the end point of an open curve: s = length())
  std::size_t piece = 0;
  double u = 0.0;
  double s = 0.0;
  double error = 0.0;  // ArcLocation::error
  Vec3 position{0.0};
};

struct EvenSpacing {
  double spacing = 0.0;
  double length = 0.0;
  bool closed = false;
  std::vector<SpacedPoint> points;
  double worst_error = 0.0;  // max over points of error
};

// The points of the header's rule for spacing D (finite, > 0; else Error(BadInput)); more than
// max_points points throws Error(LimitExceeded) before any is located.
EvenSpacing even_spacing(const PiecesArcLength& table, double spacing,
                         std::uint64_t max_points = 100'000'000);
// How many points that is (the same rule), without locating them.
std::uint64_t even_spacing_count(double length, double spacing, bool closed);

}  // namespace vks

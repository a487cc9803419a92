// Catmull-Rom curves with uniform, centripetal or chordal parameterization (Yuksel, Schaefer
// and Keyser, "Parameterization and applications of Catmull-Rom curves", CAD 43(7), 2011).
//
// Segment k runs from p_k+1 to p_k+2 (as BasisType::CatmullRom's segment k). Its knots are
// t_0 = 0 and t_i+1 = t_i + d_i with the intervals d_i = |p_i+1 - p_i|^alpha, and the segment
// is the cubic that the Barry-Goldman pyramid of linear interpolations over t_0 .. t_3
// evaluates on [t_1, t_2]. It is returned as cubic Bezier control points for u in [0, 1],
// u = (t - t_1) / d_1, so that de_casteljau() and the GPU's Bezier path evaluate it.
//
// alpha 0 is the uniform Catmull-Rom curve with tension 0.5; alpha 0.5 (centripetal) never
// forms a cusp or a self-intersection within a segment, alpha 1 is chordal.
//
// Coincident consecutive points (d_i = 0 for alpha > 0) have no direction to interpolate. The
// pyramid's terms (p_i+1 - p_i) / d_i are then taken as 0, their limit as the points merge
// when alpha < 1 (|p_i+1 - p_i| / d_i = |p_i+1 - p_i|^(1 - alpha)). So a repeated end point
// gives a zero tangent there, two equal middle points a segment that stays at that point, and
// no input of finite points gives NaN. For alpha = 1 the limit depends on the direction of
// approach; 0 is used as well.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "vkspline/core/vec.hpp"

namespace vks {

inline constexpr double kUniformAlpha = 0.0;
inline constexpr double kCentripetalAlpha = 0.5;
inline constexpr double kChordalAlpha = 1.0;

// The knot intervals d_0, d_1, d_2 = |p1 - p0|^alpha, |p2 - p1|^alpha, |p3 - p2|^alpha (the
// length is computed without overflow or underflow, so d_i is 0 only for equal points).
std::array<double, 3> catmull_rom_intervals(const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                            const Vec3& p3, double alpha);

// The segment from p1 to p2 as Bezier control points over u in [0, 1]. alpha in [0, 1]
// (not checked here: the curve functions below check it).
Segment catmull_rom_segment(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                            double alpha);
// The same for given knot intervals d_0, d_1, d_2 (>= 0): what the GPU computes from its own,
// rounded intervals (its error bound perturbs them).
Segment catmull_rom_segment(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                            const std::array<double, 3>& intervals);

// Every segment of the curve: open n >= 4 points give n - 3 segments, closed n >= 3 give n
// (indices wrap). Throws SplineError for too few points, a non-finite coordinate or an alpha
// that is not a number in [0, 1].
std::vector<Segment> catmull_rom_segments(std::span<const Vec3> points, double alpha, bool closed);

// The knots t_i at the points the segments join: t_1 = 0 at the first segment's start, then
// t_k+2 = t_k+1 + d_1 of segment k; one per segment plus one. They give a global parameter in
// which the curve is C1 (the u of each segment is (t - t_k+1) / (t_k+2 - t_k+1)). Same checks
// as catmull_rom_segments.
std::vector<double> catmull_rom_knots(std::span<const Vec3> points, double alpha, bool closed);

}  // namespace vks

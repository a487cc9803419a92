// What every GPU pass reads: one resident curve, whatever its kind. A uniform cubic is its
// resident control points read as a CurveSpec (basis, tension, closed flag); a NURBS or a
// parameterized Catmull-Rom curve is its resident pieces. The passes (gpu::Evaluator,
// gpu::Subdivider, gpu::Tessellator) take a CurveSource, so each has one entry point:
//
//   evaluator.sample({resident, spec}, 16, consume);   // a uniform cubic
//   evaluator.sample(pieces, 16, consume);             // pieces convert implicitly
//
// A CurveSource refers to the resident data; it owns nothing and must not outlive it. Making
// one does no GPU work and allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vkspline/core/spline.hpp"
#include "vkspline/core/vec.hpp"

namespace vks::gpu {

class Context;
class ResidentCurve;
class ResidentPieces;
namespace detail {
struct TimingAccess;  // the benchmarks' timing hooks (gpu/detail/timing.hpp): passes befriend it
}  // namespace detail

class CurveSource {
 public:
  // A uniform cubic. Throws SplineError when the point count does not suit spec's basis (and
  // closed flag), the tension is not finite, or the points were uploaded away from the world
  // origin with other roles than the basis reads (ResidentOptions::roles: point_roles(basis)).
  CurveSource(const ResidentCurve& curve, const CurveSpec& spec);
  // Pieces (NURBS, parameterized Catmull-Rom). Throws SplineError when there are none.
  CurveSource(const ResidentPieces& pieces);  // NOLINT(google-explicit-constructor): by design

  Context& context() const;
  bool is_pieces() const { return pieces_ != nullptr; }
  // The uniform cubic's points and spec (is_pieces() false), or the pieces (true). Asking for
  // the other kind's throws Error(Internal).
  const ResidentCurve& curve() const;
  const CurveSpec& spec() const;
  const ResidentPieces& pieces() const;

  // Segments (the pieces of pieces), at least 1.
  std::uint64_t segment_count() const { return segments_; }
  bool closed() const;
  // Every position a pass reads or writes is relative to it (core/local_origin.hpp): add it,
  // in double, for world coordinates, or draw with relative_to_origin(view_projection, it).
  const Vec3& origin() const;
  // A Natural uniform cubic: its gather source (the tangents) is solved on the GPU first.
  bool natural() const { return !is_pieces() && spec_.basis == BasisType::Natural; }

  // Throws Error(BadInput) when the resident data belongs to another context than `pass`'s.
  void check_context(const Context& pass) const;

 private:
  const ResidentCurve* curve_ = nullptr;
  CurveSpec spec_;
  const ResidentPieces* pieces_ = nullptr;
  std::uint64_t segments_ = 0;
};

}  // namespace vks::gpu

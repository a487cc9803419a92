// Curves that are not uniform cubics (NURBS of degree 1 to VKS_MAX_PIECE_DEGREE, Catmull-Rom
// with centripetal or chordal parameterization) as the GPU evaluates them: pieces, rational
// Bezier curves of one degree, derived on the GPU from data uploaded once (spline_layout.h,
// "Pieces"). gpu::Evaluator samples them and gpu::Subdivider subdivides them like the
// uniform cubics: the same rows, the same vertices, segment k = piece k.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <glm/vec4.hpp>
#include <optional>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/curve_source.hpp"

namespace vks::gpu {

class Context;
class ResidentCurve;

class ResidentPieces {
 public:
  // A NURBS: uploads its homogeneous points relative to the origin (float32 (w (P - o), w),
  // o = `origin`, or by default vks::local_origin of the control points), its knots as float
  // pairs (hi, lo) and the knot index of each non-empty span, once, then computes the pieces
  // (nurbs_pieces.comp) and waits. `closed`: a periodic curve (make_periodic_nurbs), whose
  // samples have no final u = 1 row. Costs three uploads (points, knots, spans: three
  // staging copies, each a submission and wait), a compute pipeline built for the call, the
  // pieces buffer (16 (degree + 1) bytes a piece) and one more submission and wait. Throws
  // SplineError for a homogeneous coordinate that is not a finite float32 or a weight that
  // float32 rounds to 0, Error(LimitExceeded) when a buffer would pass
  // maxStorageBufferRange, and VulkanError.
  static ResidentPieces nurbs(Context& context, const NurbsCurve& curve, bool closed,
                              std::optional<Vec3> origin = std::nullopt);

  // Catmull-Rom with knot intervals |p_i+1 - p_i|^alpha (catmull_rom_param.hpp), from points
  // already resident: nothing is uploaded; the pieces (cubic, w = 1) are computed on the GPU
  // (catmull_rom_pieces.comp): a compute pipeline built for the call, the pieces buffer
  // (64 bytes a piece) and one submission and wait. The pieces share the points' origin().
  // alpha in (0, 1]; open curves need 4 points, closed 3. Throws SplineError otherwise, or
  // for points held as Hermite pairs away from the origin (ResidentOptions::roles),
  // Error(LimitExceeded) when the pieces would pass maxStorageBufferRange, and VulkanError.
  static ResidentPieces catmull_rom(const ResidentCurve& points, double alpha, bool closed);

  // A uniform cubic (`source`, not pieces) as pieces: segment k's cubic Bezier points (w = 1)
  // b = C G, C = Mbez^-1 B rounded once to float32, computed on the GPU from the resident
  // points exactly as gpu::Subdivider forms them (a Natural curve's tangents are solved on the
  // GPU first). What the geometry queries read, so that one set of shaders serves every kind.
  // Nothing is uploaded; costs a compute pipeline built for the call (and a Natural solver's
  // pivot table), the pieces buffer (64 bytes a segment) and one submission and wait. The
  // pieces share the source's origin() and closed flag (piece k = segment k). Throws
  // Error(BadInput) for a source that already is pieces, Error(LimitExceeded) when the pieces
  // would pass maxStorageBufferRange, and VulkanError.
  static ResidentPieces bezier(const CurveSource& source);

  Context& context() const { return *context_; }
  int degree() const { return degree_; }
  std::size_t piece_count() const { return piece_count_; }
  bool closed() const { return closed_; }
  // The pieces' points are relative to it, and so are the passes' positions.
  const Vec3& origin() const { return origin_; }
  // False when every weight is the same (a polynomial curve: NurbsCurve::rational()).
  bool rational() const { return rational_; }
  // vec4[piece_count * (degree + 1)]: Q_kj at k (degree + 1) + j, device-local.
  VkBuffer pieces_buffer() const { return pieces_.get(); }
  // Bytes this object copied to the device (0 for catmull_rom: the points were resident).
  std::uint64_t uploaded_bytes() const { return uploaded_bytes_; }

  // Copies the pieces back (read_device_buffer: a readback buffer, a transfer and a wait):
  // for tests and tools.
  std::vector<glm::vec4> read_pieces() const;

 private:
  ResidentPieces() = default;
  Context* context_ = nullptr;
  int degree_ = 0;
  std::size_t piece_count_ = 0;
  bool closed_ = false;
  bool rational_ = false;
  Vec3 origin_{0.0};
  Buffer sources_[3];  // NURBS: points, knots, spans (kept: they are the curve)
  Buffer pieces_;
  std::uint64_t uploaded_bytes_ = 0;
};

}  // namespace vks::gpu

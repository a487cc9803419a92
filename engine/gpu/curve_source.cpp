#include "vkspline/gpu/curve_source.hpp"

#include <cmath>

#include "vkspline/core/error.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu {

CurveSource::CurveSource(const ResidentCurve& curve, const CurveSpec& spec)
    : curve_(&curve), spec_(spec) {
  const std::size_t n = curve.point_count();
  if (auto error = point_count_error(spec.basis, n, spec.closed)) throw SplineError(*error);
  if (!std::isfinite(spec.tension)) throw SplineError("the tension must be a finite number");
  segments_ = vks::segment_count(spec.basis, n, spec.closed);
}

CurveSource::CurveSource(const ResidentPieces& pieces)
    : pieces_(&pieces), segments_(pieces.piece_count()) {
  if (segments_ == 0) throw SplineError("the curve has no pieces");
}

Context& CurveSource::context() const {
  return is_pieces() ? pieces_->context() : curve_->context();
}

const ResidentCurve& CurveSource::curve() const {
  if (is_pieces()) throw Error(ErrorCode::Internal, "a CurveSource of pieces has no points");
  return *curve_;
}

const CurveSpec& CurveSource::spec() const {
  if (is_pieces()) throw Error(ErrorCode::Internal, "a CurveSource of pieces has no CurveSpec");
  return spec_;
}

const ResidentPieces& CurveSource::pieces() const {
  if (!is_pieces()) throw Error(ErrorCode::Internal, "a uniform CurveSource has no pieces");
  return *pieces_;
}

bool CurveSource::closed() const {
  return is_pieces() ? pieces_->closed() : spec_.closed;
}

void CurveSource::check_context(const Context& pass) const {
  if (&context() == &pass) return;
  throw Error(ErrorCode::BadInput, is_pieces()
                                       ? "the resident pieces belong to another gpu::Context"
                                       : "the resident curve belongs to another gpu::Context");
}

}  // namespace vks::gpu

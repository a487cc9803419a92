#include "vkspline/gpu/curve_source.hpp"

#include <cmath>
#include <string>

#include "vkspline/core/error.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu {

CurveSource::CurveSource(const ResidentCurve& curve, const CurveSpec& spec)
    : curve_(&curve), spec_(spec) {
  const std::size_t n = curve.point_count();
  if (auto error = point_count_error(spec.basis, n, spec.closed)) throw SplineError(*error);
  if (!std::isfinite(spec.tension)) throw SplineError("the tension must be a finite number");
  // At the world origin the roles do not matter (nothing was moved); away from it, a Hermite
  // list read as positions (or the reverse) would have its tangents moved by the origin.
  if (curve.roles() != point_roles(spec.basis) && curve.origin() != Vec3(0.0)) {
    throw SplineError(std::string("these points were uploaded relative to a local origin as ") +
                      (curve.roles() == PointRoles::HermitePairs
                           ? "Hermite pairs (position, tangent)"
                           : "positions") +
                      ", but " + std::string(basis_name(spec.basis)) + " reads them as " +
                      (spec.basis == BasisType::Hermite ? "Hermite pairs" : "positions") +
                      ": make the ResidentCurve with ResidentOptions::roles = point_roles(basis)");
  }
  segments_ = vks::segment_count(spec.basis, n, spec.closed);
}

const Vec3& CurveSource::origin() const {
  return is_pieces() ? pieces_->origin() : curve_->origin();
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

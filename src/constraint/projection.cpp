#include "apfc/constraint/projection.hpp"

#include <algorithm>
#include <cmath>

namespace apfc {

ManifoldProjector::ManifoldProjector(const HolonomicConstraint& constraint)
    : c_(constraint),
      data_(constraint.createData()),
      phi_(constraint.dim()),
      y_(constraint.dim()),
      J_(constraint.dim(), constraint.nq()),
      JJt_(constraint.dim(), constraint.dim()),
      llt_(constraint.dim()) {}

double ManifoldProjector::residual(const VectorCRef& q) noexcept {
  c_.phi(q, *data_, phi_);
  return phi_.cwiseAbs().maxCoeff();
}

Status ManifoldProjector::projectConfiguration(VectorRef q, double tol, int max_iter) noexcept {
  for (int it = 0; it <= max_iter; ++it) {
    c_.phi(q, *data_, phi_);
    if (!phi_.allFinite()) return Status::NonFinite;
    if (phi_.cwiseAbs().maxCoeff() <= tol) return Status::Ok;
    if (it == max_iter) break;
    // minimum-norm Gauss-Newton step
    c_.jacobian(q, *data_, J_);
    JJt_.noalias() = J_ * J_.transpose();
    llt_.compute(JJt_);
    if (llt_.info() != Eigen::Success) return Status::SingularConstraint;
    y_ = phi_;
    llt_.solveInPlace(y_);
    q.noalias() -= J_.transpose() * y_;
  }
  return Status::ProjectionFailed;
}

Status ManifoldProjector::projectVelocity(const VectorCRef& q, VectorRef qd) noexcept {
  c_.jacobian(q, *data_, J_);
  JJt_.noalias() = J_ * J_.transpose();
  llt_.compute(JJt_);
  if (llt_.info() != Eigen::Success) return Status::SingularConstraint;
  y_.noalias() = J_ * qd;
  llt_.solveInPlace(y_);
  qd.noalias() -= J_.transpose() * y_;
  return Status::Ok;
}

Status ManifoldProjector::solveDependent(const Eigen::Array<bool, Eigen::Dynamic, 1>& fixed,
                                         VectorRef q, double tol, int max_iter,
                                         double max_step) noexcept {
  for (int it = 0; it <= max_iter; ++it) {
    c_.phi(q, *data_, phi_);
    if (!phi_.allFinite()) return Status::NonFinite;
    if (phi_.cwiseAbs().maxCoeff() <= tol) return Status::Ok;
    if (it == max_iter) break;
    // Newton on the free coordinates only: zero the held columns of J
    c_.jacobian(q, *data_, J_);
    for (int j = 0; j < J_.cols(); ++j)
      if (fixed[j]) J_.col(j).setZero();
    JJt_.noalias() = J_ * J_.transpose();
    llt_.compute(JJt_);
    if (llt_.info() != Eigen::Success) return Status::SingularConstraint;
    y_ = phi_;
    llt_.solveInPlace(y_);
    // damped Newton: the step J^T y scaled down to at most max_step
    double step = 0.0;
    for (int j = 0; j < J_.cols(); ++j) step = std::max(step, std::abs(J_.col(j).dot(y_)));
    const double scale = step > max_step ? max_step / step : 1.0;
    q.noalias() -= scale * (J_.transpose() * y_);
  }
  return Status::ProjectionFailed;
}

}  // namespace apfc

#include "apfc/sim/constrained_dynamics.hpp"

#include <cmath>

namespace apfc {

ConstrainedDynamics::ConstrainedDynamics(const RobotModel& model, const Vector& theta,
                                         const HolonomicConstraint& constraint,
                                         const Disturbance* disturbance,
                                         const DynamicsOptions& options)
    : model_(model),
      theta_(theta),
      constraint_(constraint),
      dist_(disturbance),
      opt_(options),
      n_(model.nq()),
      r_(constraint.dim()),
      rdata_(model.createData()),
      cdata_(constraint.createData()),
      M_(n_, n_),
      J_(r_, n_),
      MinvJt_(n_, r_),
      S_(r_, r_),
      h_(n_),
      Td_(Vector::Zero(n_)),
      rhs_(n_),
      a_free_(n_),
      b_(r_),
      phi_(r_),
      jdqd_(r_),
      Mllt_(n_),
      Sllt_(r_) {}

Status ConstrainedDynamics::solve(double t, const VectorCRef& q, const VectorCRef& qd,
                                  const VectorCRef& tau, VectorRef qdd, VectorRef lambda) noexcept {
  if (r_ != 1) return solveGeneral(t, q, qd, tau, qdd, lambda);
  Status s = unconstrained(t, q, qd, tau);
  if (s != Status::Ok) return s;

  // r = 1: S = J M^-1 J^T is a scalar, its Cholesky factor sqrt(S) and its only pivot S; the
  // pivot-ratio test of the general path reduces to S > min_rcond S
  const double S = J_.row(0).dot(MinvJt_.col(0));
  if (!(S > 0.0) || !(S > opt_.min_rcond * S)) return Status::SingularConstraint;
  if (!(S * M_.trace() > opt_.min_sigma * opt_.min_sigma)) return Status::SingularConstraint;

  // lambda = (J a_free + Jdot qd + Baumgarte terms) / S, qdd = a_free - M^-1 J^T lambda
  // divided by sqrt(S) twice, as the general path's factor does, so that both paths agree to the
  // last bit (the paper's run, chattering after 10 s, would otherwise drift by 1e-7 rad)
  const double b = constraintRhs(q, qd);
  const double L = std::sqrt(S);
  lambda(0) = (b / L) / L;
  qdd = a_free_;
  qdd.noalias() -= lambda(0) * MinvJt_.col(0);
  if (!qdd.allFinite() || !lambda.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

Status ConstrainedDynamics::solveGeneral(double t, const VectorCRef& q, const VectorCRef& qd,
                                         const VectorCRef& tau, VectorRef qdd,
                                         VectorRef lambda) noexcept {
  Status s = unconstrained(t, q, qd, tau);
  if (s != Status::Ok) return s;

  // Schur complement S = J M^-1 J^T
  S_.noalias() = J_ * MinvJt_;
  Sllt_.compute(S_);
  if (Sllt_.info() != Eigen::Success) return Status::SingularConstraint;
  // conditioning from the factor's pivots (LLT::rcond() allocates for r >= 2)
  const auto piv = Sllt_.matrixLLT().diagonal().cwiseAbs2();
  const double pivot = piv.minCoeff();
  if (!(pivot > opt_.min_rcond * piv.maxCoeff())) return Status::SingularConstraint;
  if (!(pivot * M_.trace() > opt_.min_sigma * opt_.min_sigma)) return Status::SingularConstraint;

  // lambda = S^-1 (J a_free + Jdot qd + Baumgarte terms)
  constraintRhs(q, qd);
  lambda = b_;
  Sllt_.solveInPlace(lambda);

  // qdd = a_free - M^-1 J^T lambda
  qdd = a_free_;
  qdd.noalias() -= MinvJt_ * lambda;
  if (!qdd.allFinite() || !lambda.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

Status ConstrainedDynamics::unconstrained(double t, const VectorCRef& q, const VectorCRef& qd,
                                          const VectorCRef& tau) noexcept {
  // M a_free = tau - C qd - G - T_d
  model_.mass(theta_, q, *rdata_, M_);
  model_.bias(theta_, q, qd, *rdata_, h_);
  rhs_ = tau - h_;
  if (dist_ != nullptr && dist_->active()) {
    dist_->torque(t, q, qd, Td_);
    rhs_ -= Td_;
  }
  Mllt_.compute(M_);
  if (Mllt_.info() != Eigen::Success) return Status::NonFinite;
  a_free_ = rhs_;
  Mllt_.solveInPlace(a_free_);

  // J and M^-1 J^T
  constraint_.jacobian(q, *cdata_, J_);
  MinvJt_ = J_.transpose();
  Mllt_.solveInPlace(MinvJt_);
  return Status::Ok;
}

double ConstrainedDynamics::constraintRhs(const VectorCRef& q, const VectorCRef& qd) noexcept {
  // b = J a_free + Jdot qd + 2 alpha J qd + beta^2 Phi
  constraint_.jdotQd(q, qd, *cdata_, jdqd_);
  b_.noalias() = J_ * a_free_;
  b_ += jdqd_;
  if (opt_.baumgarte_alpha > 0.0) b_.noalias() += (2.0 * opt_.baumgarte_alpha) * (J_ * qd);
  if (opt_.baumgarte_beta > 0.0) {
    constraint_.phi(q, *cdata_, phi_);
    b_ += (opt_.baumgarte_beta * opt_.baumgarte_beta) * phi_;
  }
  return b_(0);
}

}  // namespace apfc

#include "apfc/trajectory/constrained_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apfc/constraint/worktable.hpp"

namespace apfc {

ConstrainedReference::ConstrainedReference(const HolonomicConstraint& constraint,
                                           std::vector<int> independent, JointTrajectory law,
                                           const Vector& q_guess)
    : c_(constraint),
      indep_(std::move(independent)),
      law_(std::move(law)),
      data_(constraint.createData()),
      projector_(constraint),
      fixed_(Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(constraint.nq(), false)),
      q_last_(q_guess),
      qd_last_(Vector::Zero(q_guess.size())),
      x_(law_.size()),
      xd_(law_.size()),
      xdd_(law_.size()),
      rhs_(constraint.dim()),
      phi_(constraint.dim()),
      sol_(constraint.dim()),
      jdqd_(constraint.dim()),
      J_(constraint.dim(), constraint.nq()),
      J2_(constraint.dim(), constraint.dim()),
      lu_(constraint.dim()) {
  const int n = constraint.nq(), r = constraint.dim();
  if (static_cast<int>(indep_.size()) != n - r)
    throw std::invalid_argument("need n - r independent coordinates");
  if (law_.size() != n - r) throw std::invalid_argument("the time law must have n - r entries");
  if (q_guess.size() != n) throw std::invalid_argument("q_guess must have n entries");
  for (int i : indep_) {
    if (i < 0 || i >= n || fixed_[i]) throw std::invalid_argument("bad independent index");
    fixed_[i] = true;
  }
  for (int i = 0; i < n; ++i)
    if (!fixed_[i]) dep_.push_back(i);
  table_ = dynamic_cast<const PlanarWorktable*>(&constraint);
  if (table_ != nullptr && table_->nq() != 2) table_ = nullptr;
}

void ConstrainedReference::anglesAt(const VectorCRef& q) noexcept {
  // PlanarWorktable's angles theta_1 = 0 + q1, theta_2 = theta_1 + q2 (never -0: 0 + x is +0 for
  // x = -0, so equal angles are the same bits); each sine and cosine recomputed only when its
  // angle moved (the Newton of q2 holds theta_1)
  double th = 0.0;
  th += q[0];
  if (!(th == th1_)) {
    c1_ = std::cos(th), s1_ = std::sin(th);
    th1_ = th;
  }
  th += q[1];
  if (!(th == th2_)) {
    c12_ = std::cos(th), s12_ = std::sin(th);
    th2_ = th;
  }
}

void ConstrainedReference::phiAt(const VectorCRef& q) noexcept {
  if (table_ == nullptr || generic_) return c_.phi(q, *data_, phi_);
  anglesAt(q);
  const std::vector<double>& l = table_->lengths();
  double y = 0.0;
  y += l[0] * s1_;
  y += l[1] * s12_;
  phi_[0] = y - table_->height();
}

void ConstrainedReference::jacobianAt(const VectorCRef& q) noexcept {
  if (table_ == nullptr || generic_) return c_.jacobian(q, *data_, J_);
  anglesAt(q);
  // PlanarWorktable::jacobian: J_2 = l2 cos theta_2, J_1 = l1 cos theta_1 + J_2
  table_->jacobian2(c1_, c12_, J_);
}

void ConstrainedReference::jdotQdAt(const VectorCRef& q, const VectorCRef& qd) noexcept {
  if (table_ == nullptr || generic_) return c_.jdotQd(q, qd, *data_, jdqd_);
  anglesAt(q);
  const std::vector<double>& l = table_->lengths();
  double thd = 0.0, acc = 0.0;
  thd += qd[0];
  acc -= l[0] * s1_ * thd * thd;
  thd += qd[1];
  acc -= l[1] * s12_ * thd * thd;
  jdqd_[0] = acc;
}

Status ConstrainedReference::complete(VectorRef q, VectorRef qd) noexcept {
  // dependent positions by Newton from the guess (or the last solution)
  for (int i : dep_) q[i] = q_last_[i];
  Status s =
      dep_.size() == 1 && !generic_ ? solveOneDependent(q) : projector_.solveDependent(fixed_, q);
  if (s != Status::Ok) return s;
  q_last_ = q;
  // dependent velocities from J_2 qd^2 = -J_1 qd^1
  jacobianAt(q);
  rhs_.setZero();
  for (int i : indep_) rhs_.noalias() -= J_.col(i) * qd[i];
  for (int k = 0; k < static_cast<int>(dep_.size()); ++k) J2_.col(k) = J_.col(dep_[k]);
  // r = 1: J_2 is a scalar, its LU factor itself (the same division the LU solve makes)
  if (dep_.size() == 1) {
    if (!(std::abs(J2_(0, 0)) > 1e-12)) return Status::SingularConstraint;
    qd[dep_[0]] = rhs_(0) / J2_(0, 0);
    return Status::Ok;
  }
  lu_.compute(J2_);
  if (!(std::abs(lu_.determinant()) > 1e-12)) return Status::SingularConstraint;
  sol_ = lu_.solve(rhs_);
  for (int k = 0; k < static_cast<int>(dep_.size()); ++k) qd[dep_[k]] = sol_[k];
  return Status::Ok;
}

Status ConstrainedReference::solveOneDependent(VectorRef q) noexcept {
  // ManifoldProjector::solveDependent's damped Newton with its defaults (DependentSolveDefaults),
  // its operations in its order: with one free coordinate d, J J^T is J_d^2 (the held columns
  // zeroed add exact zeros), its Cholesky factor sqrt(J_d^2), the step J^T (J J^T)^-1 Phi is
  // (Phi / L) / L times J_d
  constexpr double tol = DependentSolveDefaults::tol, max_step = DependentSolveDefaults::max_step;
  constexpr int max_iter = DependentSolveDefaults::max_iter;
  const int d = dep_[0];
  for (int it = 0; it <= max_iter; ++it) {
    phiAt(q);
    const double phi = phi_[0];
    if (!std::isfinite(phi)) return Status::NonFinite;
    if (std::abs(phi) <= tol) return Status::Ok;
    if (it == max_iter) break;
    jacobianAt(q);
    const double Jd = J_(0, d), a = Jd * Jd;
    if (a <= 0.0) return Status::SingularConstraint;  // the LLT's test (NaN passes it)
    const double L = std::sqrt(a), y = phi / L / L;
    // the largest entry of J^T y over every column, the held ones zero
    double step = 0.0;
    for (int j = 0; j < J_.cols(); ++j)
      step = std::max(step, std::abs((fixed_[j] ? 0.0 : J_(0, j)) * y));
    const double scale = step > max_step ? max_step / step : 1.0;
    q[d] -= scale * (Jd * y);
  }
  return Status::ProjectionFailed;
}

Status ConstrainedReference::evaluateTable(double t, Reference& ref) noexcept {
  // evaluate() and complete() with one independent coordinate i and one dependent d: the same
  // operations (the 1 x 1 products and sums of their Eigen expressions) in scalars
  law_.evaluate(t, x_, xd_, xdd_);
  const int i = indep_[0], d = dep_[0];
  ref.q[i] = x_[0], ref.qd[i] = xd_[0], ref.qdd[i] = xdd_[0];
  if (have_last_) q_last_[d] += qd_last_[d] * (t - t_last_);
  ref.q[d] = q_last_[d];
  const Status s = solveOneDependent(ref.q);
  if (s != Status::Ok) return s;
  q_last_[0] = ref.q[0], q_last_[1] = ref.q[1];
  jacobianAt(ref.q);
  const double Jd = J_(0, d);
  J2_(0, 0) = Jd;
  if (!(std::abs(Jd) > 1e-12)) return Status::SingularConstraint;
  double rhs = 0.0;
  rhs -= J_(0, i) * ref.qd[i];
  ref.qd[d] = rhs / Jd;
  t_last_ = t;
  qd_last_[0] = ref.qd[0], qd_last_[1] = ref.qd[1];
  have_last_ = true;
  jdotQdAt(ref.q, ref.qd);
  rhs = -jdqd_[0];
  rhs -= J_(0, i) * ref.qdd[i];
  ref.qdd[d] = rhs / Jd;
  return Status::Ok;
}

Status ConstrainedReference::evaluate(double t, Reference& ref) noexcept {
  if (table_ != nullptr && !generic_ && indep_.size() == 1) return evaluateTable(t, ref);
  law_.evaluate(t, x_, xd_, xdd_);
  for (int k = 0; k < static_cast<int>(indep_.size()); ++k) {
    ref.q[indep_[k]] = x_[k];
    ref.qd[indep_[k]] = xd_[k];
    ref.qdd[indep_[k]] = xdd_[k];
  }
  // seed Newton with the last solution extrapolated along its velocity (one iteration, usually)
  if (have_last_) {
    const double dt = t - t_last_;
    for (int i : dep_) q_last_[i] += qd_last_[i] * dt;
  }
  Status s = complete(ref.q, ref.qd);
  if (s != Status::Ok) return s;
  t_last_ = t;
  qd_last_ = ref.qd;
  have_last_ = true;
  // dependent accelerations: J_2 qdd^2 = -J_1 qdd^1 - Jdot qd (J2_ and lu_ hold J_2 at ref.q)
  jdotQdAt(ref.q, ref.qd);
  rhs_ = -jdqd_;
  for (int i : indep_) rhs_.noalias() -= J_.col(i) * ref.qdd[i];
  if (dep_.size() == 1) {
    ref.qdd[dep_[0]] = rhs_(0) / J2_(0, 0);  // J_2 at ref.q, checked non-singular in complete()
    return Status::Ok;
  }
  sol_ = lu_.solve(rhs_);
  for (int k = 0; k < static_cast<int>(dep_.size()); ++k) ref.qdd[dep_[k]] = sol_[k];
  return Status::Ok;
}

}  // namespace apfc

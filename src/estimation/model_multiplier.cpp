#include "apfc/estimation/model_multiplier.hpp"

#include <cmath>

namespace apfc {

namespace {

// reciprocal condition below which S_hat or the fixed-point matrix counts as singular
constexpr double kMinRcond = 1e-12;

// Cheap reciprocal-condition estimates from the factors' diagonals, (min/max L_ii)^2 for
// Cholesky and min/max |U_ii| for LU: optimistic estimates (for Cholesky an upper bound of the
// true rcond), enough to catch a lost rank.
// (Eigen's rcond() allocates its work vectors for r > 1, so it cannot run in the loop.)
double rcondEstimate(const Eigen::LLT<Matrix>& llt) noexcept {
  const auto d = llt.matrixLLT().diagonal();
  const double lo = d.minCoeff(), hi = d.maxCoeff();
  return hi > 0.0 ? (lo / hi) * (lo / hi) : 0.0;
}
double rcondEstimate(const Eigen::PartialPivLU<Matrix>& lu) noexcept {
  const auto d = lu.matrixLU().diagonal().cwiseAbs();
  const double hi = d.maxCoeff();
  return hi > 0.0 ? d.minCoeff() / hi : 0.0;
}

// M = L L^T in place (L in the lower triangle of the column-major n x n M), row by row as Eigen's
// unblocked LLT: L_kk = sqrt(M_kk - s_kk), L_ik = (M_ik - s_ik) / L_kk (i > k), s_ik = sum_j L_ij L_kj
// over j < k summed in order; written out for the multiplier's small n (Eigen's dynamic-size LLT
// spends more on its gemv calls and its norm than on these n^3 / 6 products), the same operations
// in the same order, so the same bits; false on a pivot <= 0, as Eigen's test
bool choleskyInPlace(int n, double* M) noexcept {
  for (int k = 0; k < n; ++k) {
    double* ck = M + static_cast<Eigen::Index>(k) * n;
    double x = ck[k];
    if (k > 0) {
      double s = M[k] * M[k];
      for (int j = 1; j < k; ++j) s += M[j * n + k] * M[j * n + k];
      x -= s;
    }
    if (x <= 0.0) return false;
    x = std::sqrt(x);
    ck[k] = x;
    for (int i = k + 1; i < n; ++i) {
      if (k > 0) {
        double s = M[i] * M[k];
        for (int j = 1; j < k; ++j) s += M[j * n + i] * M[j * n + k];
        ck[i] -= s;
      }
      ck[i] /= x;
    }
  }
  return true;
}

}  // namespace

ModelMultiplierEstimator::ModelMultiplierEstimator(const RobotModel& model,
                                                   const HolonomicConstraint& constraint)
    : model_(model),
      constraint_(constraint),
      n_(model.nq()),
      r_(constraint.dim()),
      rdata_(model.createData()),
      cdata_(constraint.createData()),
      M_(Matrix::Zero(n_, n_)),
      J_(Matrix::Zero(r_, n_)),
      MinvJt_(Matrix::Zero(n_, r_)),
      S_(Matrix::Zero(r_, r_)),
      MinvF_(Matrix::Zero(n_, r_)),
      A_(Matrix::Zero(r_, r_)),
      L_(Matrix::Zero(r_, n_)),
      h_(Vector::Zero(n_)),
      a_(Vector::Zero(n_)),
      b_(Vector::Zero(r_)),
      jdqd_(Vector::Zero(r_)),
      zero_n_(Vector::Zero(n_)),
      w_(Vector::Zero(n_)),
      Mllt_(n_),
      Sllt_(r_),
      Alu_(r_) {}

Status ModelMultiplierEstimator::prepare(const VectorCRef& theta, const VectorCRef& q,
                                         const VectorCRef& qd, const VectorCRef& tau) noexcept {
  // M_hat = L L^T and the unconstrained acceleration a = M_hat^-1 (tau - C_hat qd - G_hat)
  model_.mass(theta, q, *rdata_, M_);
  Mllt_.compute(M_);
  // M_hat not positive definite
  if (Mllt_.info() != Eigen::Success) return Status::IndefiniteInertia;
  model_.bias(theta, q, qd, *rdata_, h_);
  a_ = tau - h_;
  Mllt_.solveInPlace(a_);
  // S_hat = J M_hat^-1 J^T
  constraint_.jacobian(q, *cdata_, J_);
  MinvJt_ = J_.transpose();
  Mllt_.solveInPlace(MinvJt_);
  S_.noalias() = J_ * MinvJt_;
  // b = J a + Jdot qd: minus the constraint acceleration the free motion would violate
  constraint_.jdotQd(q, qd, *cdata_, jdqd_);
  b_.noalias() = J_ * a_;
  b_ += jdqd_;
  minvjt_valid_ = true;
  return Status::Ok;
}

Status ModelMultiplierEstimator::prepareOne(const VectorCRef& theta, const VectorCRef& q,
                                            const VectorCRef& qd, const VectorCRef& tau) noexcept {
  // M_hat = L L^T, L in M_'s lower triangle (choleskyInPlace(); minvJt() reads it)
  model_.mass(theta, q, *rdata_, M_);
  if (!choleskyInPlace(n_, M_.data())) return Status::IndefiniteInertia;
  model_.bias(theta, q, qd, *rdata_, h_);
  // w = L^-1 J^T, z = L^-1 (tau - h_hat): S_hat = w . w, J M_hat^-1 (tau - h_hat) = w . z
  constraint_.jacobian(q, *cdata_, J_);
  w_ = J_.row(0).transpose();
  M_.triangularView<Eigen::Lower>().solveInPlace(w_);
  a_ = tau - h_;
  M_.triangularView<Eigen::Lower>().solveInPlace(a_);
  S_(0, 0) = w_.squaredNorm();
  // b = J M_hat^-1 (tau - h_hat) + Jdot qd
  constraint_.jdotQd(q, qd, *cdata_, jdqd_);
  b_(0) = w_.dot(a_) + jdqd_(0);
  minvjt_valid_ = false;
  return Status::Ok;
}

const Matrix& ModelMultiplierEstimator::minvJt() noexcept {
  if (!minvjt_valid_) {
    // M_hat^-1 J^T = L^-T w (prepareOne()'s factor; prepare() sets the flag itself)
    MinvJt_.col(0) = w_;
    M_.adjoint().triangularView<Eigen::Upper>().solveInPlace(MinvJt_.col(0));
    minvjt_valid_ = true;
  }
  return MinvJt_;
}

Status ModelMultiplierEstimator::estimate(const VectorCRef& theta, const VectorCRef& q,
                                          const VectorCRef& qd, const VectorCRef& tau,
                                          VectorRef lambda_hat) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  if (r_ == 1) {
    // closed form: lambda_hat = b / S_hat (S_hat's factor has rcond 1 when S_hat > 0)
    const Status st = prepareOne(theta, q, qd, tau);
    if (st != Status::Ok) return st;
    if (!(S_(0, 0) > 0.0)) return Status::SingularConstraint;
    lambda_hat(0) = b_(0) / S_(0, 0);
    if (!lambda_hat.allFinite()) return Status::NonFinite;
    return Status::Ok;
  }
  const Status st = prepare(theta, q, qd, tau);
  if (st != Status::Ok) return st;
  Sllt_.compute(S_);
  if (Sllt_.info() != Eigen::Success || !(rcondEstimate(Sllt_) > kMinRcond))
    return Status::SingularConstraint;
  lambda_hat = b_;
  Sllt_.solveInPlace(lambda_hat);
  if (!lambda_hat.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

Status ModelMultiplierEstimator::estimateFixedPoint(const VectorCRef& theta, const VectorCRef& q,
                                                    const VectorCRef& qd, const VectorCRef& tau0,
                                                    const MatrixCRef& F,
                                                    VectorRef lambda_hat) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  const Status st = prepare(theta, q, qd, tau0);
  if (st != Status::Ok) return st;
  // (S_hat + J M_hat^-1 F) lambda_hat = J M_hat^-1 (tau0 - h_hat) + Jdot qd
  MinvF_ = F;
  Mllt_.solveInPlace(MinvF_);
  A_ = S_;
  A_.noalias() += J_ * MinvF_;
  Alu_.compute(A_);
  if (!(rcondEstimate(Alu_) > kMinRcond)) return Status::SingularConstraint;
  lambda_hat = Alu_.solve(b_);
  if (!lambda_hat.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

Status ModelMultiplierEstimator::affine(const VectorCRef& theta, const VectorCRef& q,
                                        const VectorCRef& qd, VectorRef a, MatrixRef L) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  if (r_ != 1) return affineGeneral(theta, q, qd, a, L);
  // closed form: a = b / S_hat at zero torque, L = (M_hat^-1 J^T)^T / S_hat
  zero_n_.setZero();
  const Status st = prepareOne(theta, q, qd, zero_n_);
  if (st != Status::Ok) return st;
  const double S = S_(0, 0);
  if (!(S > 0.0)) return Status::SingularConstraint;
  a(0) = b_(0) / S;
  L = minvJt().transpose() / S;
  if (!a.allFinite() || !L.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

Status ModelMultiplierEstimator::affineGeneral(const VectorCRef& theta, const VectorCRef& q,
                                               const VectorCRef& qd, VectorRef a,
                                               MatrixRef L) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  // the estimate at zero torque, a = S_hat^-1 (Jdot qd - J M_hat^-1 h_hat), and the torque map
  zero_n_.setZero();
  const Status st = prepare(theta, q, qd, zero_n_);
  if (st != Status::Ok) return st;
  Sllt_.compute(S_);
  if (Sllt_.info() != Eigen::Success || !(rcondEstimate(Sllt_) > kMinRcond))
    return Status::SingularConstraint;
  a = b_;
  Sllt_.solveInPlace(a);
  L = MinvJt_.transpose();
  Sllt_.solveInPlace(L);
  if (!a.allFinite() || !L.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

const Matrix& ModelMultiplierEstimator::torqueMap() noexcept {
  // L = S^-1 (M^-1 J^T)^T = S^-1 J M^-1 (M symmetric), from the last call's factors
  Sllt_.compute(S_);
  L_ = minvJt().transpose();
  Sllt_.solveInPlace(L_);
  return L_;
}

}  // namespace apfc

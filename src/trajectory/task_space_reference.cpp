#include "apfc/trajectory/task_space_reference.hpp"

#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace apfc {

namespace {

class ConstraintPointKinematics final : public PointKinematics {
 public:
  ConstraintPointKinematics(
      const HolonomicConstraint& c,
      std::function<void(const VectorCRef&, ConstraintData&, VectorRef)> position)
      : c_(c), data_(c.createData()), position_(std::move(position)) {}
  int dim() const override { return c_.sensorDim(); }
  int nq() const override { return c_.nq(); }
  void position(const VectorCRef& q, VectorRef p) override { position_(q, *data_, p); }
  void jacobian(const VectorCRef& q, MatrixRef J) override { c_.sensorJacobian(q, *data_, J); }

 private:
  const HolonomicConstraint& c_;
  std::unique_ptr<ConstraintData> data_;
  std::function<void(const VectorCRef&, ConstraintData&, VectorRef)> position_;
};

}  // namespace

std::unique_ptr<PointKinematics> makePointKinematics(
    const HolonomicConstraint& constraint,
    std::function<void(const VectorCRef& q, ConstraintData& data, VectorRef p)> position) {
  return std::make_unique<ConstraintPointKinematics>(constraint, std::move(position));
}

TaskSpaceReference::TaskSpaceReference(const HolonomicConstraint& constraint, PointKinematics& kin,
                                       const TaskPath& path, const Vector& q_seed,
                                       const Vector& posture, double t0, double duration,
                                       const TaskReferenceOptions& opt)
    : c_(constraint),
      data_(constraint.createData()),
      projector_(constraint),
      t0_(t0),
      h_(opt.grid_dt),
      n_(constraint.nq()),
      r_(constraint.dim()),
      J_(constraint.dim(), constraint.nq()),
      JJt_(constraint.dim(), constraint.dim()),
      y_(constraint.dim()),
      jdqd_(constraint.dim()),
      llt_(constraint.dim()) {
  const int m = kin.dim();
  if (path.dim() != m) throw std::invalid_argument("the path and the tool point differ in size");
  nodes_ = static_cast<long>(std::ceil(duration / h_ - 1e-9)) + 2;
  Q_.resize(n_, nodes_);
  D2_.setZero(n_, nodes_);

  // inverse kinematics on the grid, each node warm-started from the previous one
  Vector q = q_seed, p(m), pd(m), pdd(m), pq(m), e(m), dq(n_);
  Matrix Jp(m, n_), A(m, m);
  for (long k = 0; k < nodes_; ++k) {
    const double t = t0 + h_ * static_cast<double>(k);
    path.evaluate(t, p, pd, pdd);
    bool converged = false;
    for (int it = 0; it < opt.max_iter; ++it) {
      kin.position(q, pq);
      e = p - pq;
      kin.jacobian(q, Jp);
      A = Jp * Jp.transpose();
      A.diagonal().array() += opt.mu * opt.mu;
      const Eigen::LLT<Matrix> llt(A);
      const Matrix Jpinv = Jp.transpose() * llt.solve(Matrix::Identity(m, m));
      const Vector null_pull = opt.k_null * (posture - q);
      dq = Jpinv * e + null_pull - Jpinv * (Jp * null_pull);
      q += dq;
      if (e.norm() < opt.tol && dq.norm() < 1e-11) {
        converged = true;
        break;
      }
    }
    kin.position(q, pq);
    const double err = (p - pq).norm();
    max_ik_error_ = std::max(max_ik_error_, err);
    if (!converged && err > 1e3 * opt.tol) {
      std::ostringstream os;
      os << "inverse kinematics of the task path failed at t = " << t << " s (tool-point error "
         << err << " m): the path leaves the arm's reach or passes a singularity";
      throw std::runtime_error(os.str());
    }
    Q_.col(k) = q;
  }

  // natural-looking cubic spline: end curvatures from one-sided differences, interior by the
  // tridiagonal system M_{k-1} + 4 M_k + M_{k+1} = 6 (y_{k+1} - 2 y_k + y_{k-1}) / h^2
  const long N = nodes_ - 1;
  if (N >= 3) {
    D2_.col(0) = (2 * Q_.col(0) - 5 * Q_.col(1) + 4 * Q_.col(2) - Q_.col(3)) / (h_ * h_);
    D2_.col(N) =
        (2 * Q_.col(N) - 5 * Q_.col(N - 1) + 4 * Q_.col(N - 2) - Q_.col(N - 3)) / (h_ * h_);
    // Thomas algorithm, all joints at once
    std::vector<double> cprime(static_cast<size_t>(N));
    Matrix dprime(n_, N);
    for (long k = 1; k < N; ++k) {
      Vector rhs = 6.0 * (Q_.col(k + 1) - 2 * Q_.col(k) + Q_.col(k - 1)) / (h_ * h_);
      if (k == 1) rhs -= D2_.col(0);
      if (k == N - 1) rhs -= D2_.col(N);
      const double denom = 4.0 - (k > 1 ? cprime[static_cast<size_t>(k - 1)] : 0.0);
      cprime[static_cast<size_t>(k)] = 1.0 / denom;
      if (k > 1) rhs -= dprime.col(k - 1);
      dprime.col(k) = rhs / denom;
    }
    for (long k = N - 1; k >= 1; --k) {
      D2_.col(k) = dprime.col(k);
      if (k < N - 1) D2_.col(k) -= cprime[static_cast<size_t>(k)] * D2_.col(k + 1);
    }
  }
}

Status TaskSpaceReference::evaluate(double t, Reference& ref) noexcept {
  // spline segment [t_k, t_k+1]
  const double x = (t - t0_) / h_;
  long k = static_cast<long>(std::floor(x));
  if (k < 0) k = 0;
  if (k > nodes_ - 2) k = nodes_ - 2;
  double s = t - (t0_ + h_ * static_cast<double>(k));
  if (s < 0) s = 0;
  if (s > h_) s = h_;
  const double a = h_ - s;
  const auto y0 = Q_.col(k), y1 = Q_.col(k + 1), m0 = D2_.col(k), m1 = D2_.col(k + 1);
  for (int i = 0; i < n_; ++i) {
    const double c0 = y0[i] / h_ - m0[i] * h_ / 6.0, c1 = y1[i] / h_ - m1[i] * h_ / 6.0;
    ref.q[i] = m0[i] * a * a * a / (6 * h_) + m1[i] * s * s * s / (6 * h_) + c0 * a + c1 * s;
    ref.qd[i] = -m0[i] * a * a / (2 * h_) + m1[i] * s * s / (2 * h_) - c0 + c1;
    ref.qdd[i] = m0[i] * a / h_ + m1[i] * s / h_;
  }
  // exactly on the manifold: position, velocity and acceleration levels
  Status st = projector_.projectConfiguration(ref.q);
  if (st != Status::Ok) return st;
  st = projector_.projectVelocity(ref.q, ref.qd);
  if (st != Status::Ok) return st;
  c_.jacobian(ref.q, *data_, J_);
  c_.jdotQd(ref.q, ref.qd, *data_, jdqd_);
  JJt_.noalias() = J_ * J_.transpose();
  llt_.compute(JJt_);
  if (llt_.info() != Eigen::Success) return Status::SingularConstraint;
  y_.noalias() = J_ * ref.qdd;
  y_ += jdqd_;
  llt_.solveInPlace(y_);
  ref.qdd.noalias() -= J_.transpose() * y_;
  return Status::Ok;
}

}  // namespace apfc

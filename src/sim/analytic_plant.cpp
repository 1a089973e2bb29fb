#include "apfc/sim/analytic_plant.hpp"

#include <cmath>

#include "apfc/constraint/worktable.hpp"

namespace apfc {

namespace {

// ManifoldProjector's projections for a two-link chain on the worktable (eq. 61, 63), in scalars:
// Phi and J of one set of angles from one sine and cosine each, by the operations of
// PlanarWorktable::phi and ::jacobian and of the projector's 1 x 1 Cholesky solve (q -= J^T
// (phi / L) / L, L = sqrt(J J^T)) in the same order, so the same bits (test
// AnalyticPlant.TwoLinkTableProjectionGivesTheProjectorBits).
struct TwoLinkTableProjection {
  double l0, l1, y0;
  double c1 = 0, s1 = 0, c12 = 0, s12 = 0;
  void angles(const double* q) {
    double th = 0.0;
    th += q[0];
    c1 = std::cos(th), s1 = std::sin(th);
    th += q[1];
    c12 = std::cos(th), s12 = std::sin(th);
  }
  double phi() const {
    double y = 0.0;
    y += l0 * s1;
    y += l1 * s12;
    return y - y0;
  }
  // J (1 x 2) at the angles and sqrt(J J^T); false when J J^T is not positive
  bool jacobian(double& J0, double& J1, double& L) const {
    J0 = l0 * c1;
    J1 = l1 * c12;
    J0 += J1;
    const double JJt = J0 * J0 + J1 * J1;
    if (JJt <= 0.0) return false;  // as Eigen's LLT: a NaN passes on
    L = std::sqrt(JJt);
    return true;
  }
  // projectConfiguration(q, 1e-12, 20), then projectVelocity(q, qd)
  Status project(double* q, double* qd) {
    constexpr double tol = 1e-12;
    constexpr int max_iter = 20;
    double J0 = 0, J1 = 0, L = 0;
    for (int it = 0; it <= max_iter; ++it) {
      angles(q);
      const double p = phi();
      if (!std::isfinite(p)) return Status::NonFinite;
      if (std::abs(p) <= tol) {
        if (!jacobian(J0, J1, L)) return Status::SingularConstraint;
        double y = J0 * qd[0] + J1 * qd[1];
        y = (y / L) / L;
        qd[0] -= J0 * y;
        qd[1] -= J1 * y;
        return Status::Ok;
      }
      if (it == max_iter) break;
      if (!jacobian(J0, J1, L)) return Status::SingularConstraint;
      const double y = (p / L) / L;
      q[0] -= J0 * y;
      q[1] -= J1 * y;
    }
    return Status::ProjectionFailed;
  }
};

}  // namespace

AnalyticPlant::AnalyticPlant(ConstrainedDynamics& dynamics, const IntegratorOptions& integrator,
                             bool project)
    : dyn_(dynamics),
      n_(dynamics.nq()),
      project_(project),
      integ_(integrator),
      projector_(dynamics.constraint()),
      q_(Vector::Zero(n_)),
      qd_(Vector::Zero(n_)),
      tau_(Vector::Zero(n_)),
      qdd_(Vector::Zero(n_)),
      lambda_(Vector::Zero(dynamics.dim())),
      x_(2 * n_, 0.0) {
  // x = [q; qd], the torque held in tau_
  rhs_ = [this](const OdeIntegrator::State& x, OdeIntegrator::State& dx, double t) {
    Eigen::Map<const Vector> q(x.data(), n_), qd(x.data() + n_, n_);
    Eigen::Map<Vector> dq(dx.data(), n_), dqd(dx.data() + n_, n_);
    dq = qd;
    return dyn_.solve(t, q, qd, tau_, dqd, lambda_);
  };
  const auto* table = dynamic_cast<const PlanarWorktable*>(&dynamics.constraint());
  if (dynamics.twoLinkTable() && table != nullptr && table->nq() == 2) {
    TwoLinkTableProjection proj{table->lengths()[0], table->lengths()[1], table->height()};
    post_ = [this, proj](OdeIntegrator::State& x, double) mutable {
      return project_ ? proj.project(x.data(), x.data() + 2) : Status::Ok;
    };
    return;
  }
  post_ = [this](OdeIntegrator::State& x, double) {
    if (!project_) return Status::Ok;
    Eigen::Map<Vector> q(x.data(), n_), qd(x.data() + n_, n_);
    Status s = projector_.projectConfiguration(q);
    if (s != Status::Ok) return s;
    return projector_.projectVelocity(q, qd);
  };
}

Status AnalyticPlant::reset(double t0, const Vector& q0, const Vector& qd0) {
  t_ = t0;
  q_ = q0;
  qd_ = qd0;
  return Status::Ok;
}

Status AnalyticPlant::advance(double dt, const VectorCRef& tau) {
  tau_ = tau;
  Eigen::Map<Vector>(x_.data(), n_) = q_;
  Eigen::Map<Vector>(x_.data() + n_, n_) = qd_;
  const Status s = integ_.integrate(x_, t_, t_ + dt, rhs_, post_);
  q_ = Eigen::Map<const Vector>(x_.data(), n_);
  qd_ = Eigen::Map<const Vector>(x_.data() + n_, n_);
  t_ += dt;
  return s;
}

Status AnalyticPlant::multipliers(const VectorCRef& tau, VectorRef lambda) {
  return dyn_.solve(t_, q_, qd_, tau, qdd_, lambda);
}

}  // namespace apfc

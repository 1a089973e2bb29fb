#include "apfc/sim/analytic_plant.hpp"

namespace apfc {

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

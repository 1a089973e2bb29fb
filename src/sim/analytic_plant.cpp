#include "apfc/sim/analytic_plant.hpp"

#include <algorithm>
#include <cmath>

#include "apfc/constraint/worktable.hpp"
#include "rk4_step.hpp"
#include "two_link_table_projection.hpp"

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
  const auto* table = dynamic_cast<const PlanarWorktable*>(&dynamics.constraint());
  if (dynamics.twoLinkTable() && table != nullptr && table->nq() == 2) {
    table_[0] = table->lengths()[0], table_[1] = table->lengths()[1], table_[2] = table->height();
    sim_detail::TwoLinkTableProjection proj{table_[0], table_[1], table_[2]};
    post_ = [this, proj](OdeIntegrator::State& x, double) mutable {
      return project_ ? proj.project(x.data(), x.data() + 2) : Status::Ok;
    };
    scalar_rk4_ = integrator.kind == IntegratorOptions::Kind::Rk4;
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
  at_angles_ = false;
  return Status::Ok;
}

Status AnalyticPlant::advanceScalar(double dt) {
  // OdeIntegrator::integrate's RK4 steps over [t, t + dt], each projected
  double x[4] = {q_[0], q_[1], qd_[0], qd_[1]}, stages[20], h = 0.0;
  auto f = [&](const double* s, double* ds, double t) {
    ds[0] = s[2];
    ds[1] = s[3];
    const Eigen::Map<const Eigen::Vector2d> q(s), qd(s + 2);
    Eigen::Map<Eigen::Vector2d> qdd(ds + 2);
    return dyn_.solve(t, q, qd, tau_, qdd, lambda_);
  };
  sim_detail::TwoLinkTableProjection proj{table_[0], table_[1], table_[2]};
  auto project = [&](double* s, double) { return project_ ? proj.project(s, s + 2) : Status::Ok; };
  at_angles_ = false;
  const Status status = sim_detail::rk4Integrate(x, 4, t_, t_ + dt, integ_.options().dt, f, project,
                                                 stages, scalar_steps_, h);
  // the projection's last angles are those of the new q (its Phi, with |Phi| <= tol, and J there)
  if (project_ && status == Status::Ok) {
    trig_[0] = proj.c1, trig_[1] = proj.s1, trig_[2] = proj.c12, trig_[3] = proj.s12;
    phi_ = proj.phi();
    at_angles_ = true;
  }
  q_ << x[0], x[1];
  qd_ << x[2], x[3];
  t_ += dt;
  return status;
}

Status AnalyticPlant::advance(double dt, const VectorCRef& tau) {
  tau_ = tau;
  if (scalar_rk4_) return advanceScalar(dt);
  at_angles_ = false;
  Eigen::Map<Vector>(x_.data(), n_) = q_;
  Eigen::Map<Vector>(x_.data() + n_, n_) = qd_;
  const Status s = integ_.integrate(x_, t_, t_ + dt, rhs_, post_);
  q_ = Eigen::Map<const Vector>(x_.data(), n_);
  qd_ = Eigen::Map<const Vector>(x_.data() + n_, n_);
  t_ += dt;
  return s;
}

Status AnalyticPlant::multipliers(const VectorCRef& tau, VectorRef lambda) {
  if (at_angles_) return dyn_.solveAtAngles(t_, q_, qd_, tau, qdd_, lambda, trig_);
  return dyn_.solve(t_, q_, qd_, tau, qdd_, lambda);
}

double AnalyticPlant::constraintResidual() {
  // ManifoldProjector::residual: |Phi| (r = 1), the projection's Phi at q when it has it
  return at_angles_ ? std::abs(phi_) : projector_.residual(q_);
}

}  // namespace apfc

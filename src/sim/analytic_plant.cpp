#include "apfc/sim/analytic_plant.hpp"

#include <algorithm>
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
  return Status::Ok;
}

Status AnalyticPlant::advanceScalar(double dt) {
  // OdeIntegrator::integrate's RK4 steps from t0 to t1
  const double t0 = t_, t1 = t_ + dt, span = t1 - t0;
  const long nsteps = std::max(1L, static_cast<long>(std::ceil(span / integ_.options().dt - 1e-9)));
  const double h = span / static_cast<double>(nsteps);
  // odeint's runge_kutta4 coefficients (explicit_generic_rk)
  const double a = 1.0 / 2.0, b0 = 1.0 / 6.0, b1 = 1.0 / 3.0, c1 = 1.0 / 2.0;
  double x[4] = {q_[0], q_[1], qd_[0], qd_[1]}, xt[4], k0[4], k1[4], k2[4], k3[4];
  Status status = Status::Ok;
  auto f = [&](const double* s, double* ds, double t) {
    ds[0] = s[2];
    ds[1] = s[3];
    const Eigen::Map<const Eigen::Vector2d> q(s), qd(s + 2);
    Eigen::Map<Eigen::Vector2d> qdd(ds + 2);
    const Status st = dyn_.solve(t, q, qd, tau_, qdd, lambda_);
    if (st != Status::Ok && status == Status::Ok) status = st;
  };
  double t = t0;
  for (long k = 0; k < nsteps; ++k) {
    f(x, k0, t);
    for (int i = 0; i < 4; ++i) xt[i] = 1.0 * x[i] + (h * a) * k0[i];
    f(xt, k1, t + c1 * h);
    for (int i = 0; i < 4; ++i) xt[i] = 1.0 * x[i] + (h * 0.0) * k0[i] + (h * a) * k1[i];
    f(xt, k2, t + c1 * h);
    for (int i = 0; i < 4; ++i)
      xt[i] = 1.0 * x[i] + (h * 0.0) * k0[i] + (h * 0.0) * k1[i] + (h * 1.0) * k2[i];
    f(xt, k3, t + 1.0 * h);
    for (int i = 0; i < 4; ++i)
      x[i] = 1.0 * x[i] + (h * b0) * k0[i] + (h * b1) * k1[i] + (h * b1) * k2[i] + (h * b0) * k3[i];
    t = (k + 1 == nsteps) ? t1 : t0 + static_cast<double>(k + 1) * h;
    ++scalar_steps_;
    if (status != Status::Ok) break;
    std::copy(x, x + 4, x_.begin());
    status = post_(x_, t);
    std::copy(x_.begin(), x_.begin() + 4, x);
    if (status != Status::Ok) break;
  }
  q_ << x[0], x[1];
  qd_ << x[2], x[3];
  t_ += dt;
  return status;
}

Status AnalyticPlant::advance(double dt, const VectorCRef& tau) {
  tau_ = tau;
  if (scalar_rk4_) return advanceScalar(dt);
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

#include "apfc/sim/integrator.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <cmath>
#include <limits>

namespace apfc {

namespace odeint = boost::numeric::odeint;
using State = OdeIntegrator::State;
using Rk4 = odeint::runge_kutta4<State>;
using Dopri5 = odeint::runge_kutta_dopri5<State>;
using Controlled = odeint::controlled_runge_kutta<Dopri5>;
using Rosenbrock = odeint::rosenbrock4_controller<odeint::rosenbrock4<double>>;
using UVector = boost::numeric::ublas::vector<double>;
using UMatrix = boost::numeric::ublas::matrix<double>;

struct OdeIntegrator::Impl {
  Rk4 rk4;
  Controlled dopri;
  Rosenbrock rosenbrock;
  State dxdt, xs, fs, fp;  // derivative; copies for the uBLAS side of rosenbrock4
  explicit Impl(const IntegratorOptions& o)
      : dopri(odeint::make_controlled(o.abs_tol, o.rel_tol, o.dt_max, Dopri5())),
        rosenbrock(o.abs_tol, o.rel_tol, o.dt_max) {}
};

OdeIntegrator::OdeIntegrator(const IntegratorOptions& options)
    : opt_(options),
      impl_(new Impl(options)),
      dt_(options.dt),
      min_taken_(std::numeric_limits<double>::infinity()) {}

OdeIntegrator::~OdeIntegrator() { delete impl_; }

Status OdeIntegrator::integrate(State& x, double t0, double t1, const Rhs& rhs,
                                const PostStep& post) {
  Status status = Status::Ok;
  // odeint's system signature; trouble is kept and ends the loop after the step
  auto sys = [&](const State& xs, State& dx, double t) {
    const Status s = rhs(xs, dx, t);
    if (s != Status::Ok && status == Status::Ok) status = s;
  };
  const double span = t1 - t0;
  const double tiny = 1e-12 * std::max(1.0, std::abs(t1));
  double t = t0;

  if (opt_.kind == IntegratorOptions::Kind::Rk4) {
    // fixed steps; the last one shortened to land on t1 exactly
    const long nsteps = std::max(1L, static_cast<long>(std::ceil(span / opt_.dt - 1e-9)));
    const double h = span / static_cast<double>(nsteps);
    for (long k = 0; k < nsteps; ++k) {
      impl_->rk4.do_step(sys, x, t, h);
      t = (k + 1 == nsteps) ? t1 : t0 + static_cast<double>(k + 1) * h;
      ++steps_;
      if (status != Status::Ok) return status;
      status = post(x, t);
      if (status != Status::Ok) return status;
    }
    dt_ = h;
    min_taken_ = std::min(min_taken_, h);
    return Status::Ok;
  }

  if (opt_.kind == IntegratorOptions::Kind::Rosenbrock4) return rosenbrock(x, t0, t1, rhs, post);

  // adaptive Dormand-Prince with a minimum step and a step budget
  impl_->dxdt.resize(x.size());
  sys(x, impl_->dxdt, t);
  if (status != Status::Ok) return status;
  double dt = std::min(dt_, opt_.dt_max);
  while (t1 - t > tiny) {
    double h = std::min(dt, t1 - t);
    const bool last = (h >= t1 - t);
    const double h_try = h;
    const auto res = impl_->dopri.try_step(sys, x, impl_->dxdt, t, h);
    if (status != Status::Ok) return status;
    if (steps_ + rejected_ >= opt_.max_steps) return Status::TooManySteps;
    if (res == odeint::success) {
      ++steps_;
      min_taken_ = std::min(min_taken_, h_try);
      if (last) t = t1;
      status = post(x, t);
      if (status != Status::Ok) return status;
      // the projection moved x: refresh the derivative (first-same-as-last no longer holds)
      sys(x, impl_->dxdt, t);
      if (status != Status::Ok) return status;
      // keep the suggested step, not the one shortened to hit t1
      dt = last ? std::max(h, dt) : h;
    } else {
      ++rejected_;
      dt = h;
      if (dt < opt_.dt_min) return Status::StepTooSmall;
    }
  }
  dt_ = dt;
  return Status::Ok;
}

Status OdeIntegrator::rosenbrock(State& x, double t0, double t1, const Rhs& rhs,
                                 const PostStep& post) {
  // odeint's rosenbrock4 (Shampine's L-stable 4th-order method with a 3rd-order error estimate) on
  // uBLAS vectors, on the autonomous form y = [x; t], y' = [f(x, t); 1]: with odeint's df/dt term
  // instead, a stiff relaxation x' = -k (x - cos t) took 100x the steps, off by 10 times the
  // tolerance (tests/integrator.cpp). The Jacobian by forward differences of the right-hand side
  // (n + 1 more evaluations per step), the step sqrt(eps) max(|y_j|, 1).
  Impl& m = *impl_;
  const std::size_t n = x.size();
  m.xs.resize(n);
  m.fs.resize(n);
  m.fp.resize(n);
  m.dxdt.resize(n);
  Status status = Status::Ok;
  auto eval = [&](const UVector& y, State& f) {
    std::copy(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n), m.xs.begin());
    const Status s = rhs(m.xs, f, y[n]);
    if (s != Status::Ok && status == Status::Ok) status = s;
  };
  auto sys = [&](const UVector& y, UVector& dy, double) {
    eval(y, m.fs);
    std::copy(m.fs.begin(), m.fs.end(), dy.begin());
    dy[n] = 1.0;
  };
  auto jac = [&](const UVector& y, UMatrix& J, double, UVector& dfdt) {
    const double sq = std::sqrt(std::numeric_limits<double>::epsilon());
    eval(y, m.dxdt);
    UVector yp = y;
    for (std::size_t j = 0; j <= n; ++j) {
      const double h = sq * std::max(std::abs(y[j]), 1.0);
      yp[j] = y[j] + h;
      eval(yp, m.fp);
      for (std::size_t i = 0; i < n; ++i) J(i, j) = (m.fp[i] - m.dxdt[i]) / h;
      J(n, j) = 0.0;
      yp[j] = y[j];
    }
    for (std::size_t i = 0; i <= n; ++i) dfdt[i] = 0.0;
  };
  UVector y(n + 1);
  std::copy(x.begin(), x.end(), y.begin());
  y[n] = t0;
  const double tiny = 1e-12 * std::max(1.0, std::abs(t1));
  double t = t0;
  double dt = std::min(dt_, opt_.dt_max);
  while (t1 - t > tiny) {
    double h = std::min(dt, t1 - t);
    const bool last = (h >= t1 - t);
    const double h_try = h;
    const auto res = m.rosenbrock.try_step(std::make_pair(sys, jac), y, t, h);
    if (status != Status::Ok) return status;
    if (steps_ + rejected_ >= opt_.max_steps) return Status::TooManySteps;
    if (res == odeint::success) {
      ++steps_;
      min_taken_ = std::min(min_taken_, h_try);
      if (last) t = t1;
      std::copy(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n), x.begin());
      status = post(x, t);
      if (status != Status::Ok) return status;
      std::copy(x.begin(), x.end(), y.begin());
      y[n] = t;
      dt = last ? std::max(h, dt) : h;
    } else {
      ++rejected_;
      dt = h;
      if (dt < opt_.dt_min) return Status::StepTooSmall;
    }
  }
  dt_ = dt;
  return Status::Ok;
}

}  // namespace apfc

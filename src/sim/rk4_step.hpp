// Odeint's runge_kutta4 step (explicit_generic_rk: its coefficients, its stage times, its zero
// terms and its sums in its order) written out on a state of n doubles, so the same bits as
// OdeIntegrator's RK4 without its std::function and vector algebra (internal to src/sim).
#pragma once

#include <algorithm>
#include <cmath>

#include "apfc/core/types.hpp"

namespace apfc::sim_detail {

// One step x(t) -> x(t + h) of dx/dt = f(x, t), f(const double* x, double* dxdt, double t); the
// stages k0..k3 and xt are n doubles each (the caller's storage: no allocation).
template <typename F>
void rk4Step(double* x, int n, double t, double h, F&& f, double* k0, double* k1, double* k2,
             double* k3, double* xt) {
  const double a = 1.0 / 2.0, b0 = 1.0 / 6.0, b1 = 1.0 / 3.0, c1 = 1.0 / 2.0;
  f(x, k0, t);
  for (int i = 0; i < n; ++i) xt[i] = 1.0 * x[i] + (h * a) * k0[i];
  f(xt, k1, t + c1 * h);
  for (int i = 0; i < n; ++i) xt[i] = 1.0 * x[i] + (h * 0.0) * k0[i] + (h * a) * k1[i];
  f(xt, k2, t + c1 * h);
  for (int i = 0; i < n; ++i)
    xt[i] = 1.0 * x[i] + (h * 0.0) * k0[i] + (h * 0.0) * k1[i] + (h * 1.0) * k2[i];
  f(xt, k3, t + 1.0 * h);
  for (int i = 0; i < n; ++i)
    x[i] = 1.0 * x[i] + (h * b0) * k0[i] + (h * b1) * k1[i] + (h * b1) * k2[i] + (h * b0) * k3[i];
}

// OdeIntegrator::integrate's RK4 from t0 to t1: the fewest equal steps of at most dt (less a
// billionth), the last landing on t1, post(x, t) after each. f(x, dxdt, t) and post return a
// Status; the first failure ends the run after its step. stages: 5 n doubles. steps counts the
// steps taken, h is their size.
template <typename F, typename Post>
Status rk4Integrate(double* x, int n, double t0, double t1, double dt, F&& f, Post&& post,
                    double* stages, long& steps, double& h) {
  const double span = t1 - t0;
  const long nsteps = std::max(1L, static_cast<long>(std::ceil(span / dt - 1e-9)));
  h = span / static_cast<double>(nsteps);
  Status status = Status::Ok;
  auto g = [&](const double* s, double* ds, double t) {
    const Status st = f(s, ds, t);
    if (st != Status::Ok && status == Status::Ok) status = st;
  };
  double *k0 = stages, *k1 = k0 + n, *k2 = k1 + n, *k3 = k2 + n, *xt = k3 + n;
  double t = t0;
  for (long k = 0; k < nsteps; ++k) {
    rk4Step(x, n, t, h, g, k0, k1, k2, k3, xt);
    t = (k + 1 == nsteps) ? t1 : t0 + static_cast<double>(k + 1) * h;
    ++steps;
    if (status != Status::Ok || (status = post(x, t)) != Status::Ok) return status;
  }
  return status;
}

}  // namespace apfc::sim_detail

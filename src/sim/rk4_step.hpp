// Odeint's runge_kutta4 step (explicit_generic_rk: its coefficients, its stage times, its zero
// terms and its sums in its order) written out on a state of n doubles, so the same bits as
// OdeIntegrator's RK4 without its std::function and vector algebra (internal to src/sim).
#pragma once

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

}  // namespace apfc::sim_detail

// Time integration with Boost.Odeint: fixed-step RK4, adaptive Dormand-Prince 5(4) or the linearly
// implicit Rosenbrock4 (L-stable, a finite-difference Jacobian), with a projection hook after every
// accepted step (to keep the state on the constraint manifold). docs/performance.md compares them.
#pragma once

#include <functional>
#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {

struct IntegratorOptions {
  // the adaptive ones (Dopri5, Rosenbrock4) share the step and tolerance settings below
  enum class Kind { Rk4, Dopri5, Rosenbrock4 } kind = Kind::Rk4;
  double dt = 1e-4;           // RK4 step; initial step of the adaptive ones [s], > 0
  double abs_tol = 1e-9;      // adaptive: absolute tolerance, > 0
  double rel_tol = 1e-9;      // adaptive: relative tolerance, > 0
  double dt_min = 1e-10;      // adaptive: a step below this ends the run with an error [s], > 0
  double dt_max = 1e-3;       // adaptive: largest step [s], > 0
  long max_steps = 20000000;  // adaptive: attempted steps per run before the run ends with an error
};

class OdeIntegrator {
 public:
  using State = std::vector<double>;
  // dx/dt = f(x, t); returns Ok or the first trouble (which ends the integration).
  using Rhs = std::function<Status(const State& x, State& dxdt, double t)>;
  // Called after every accepted step; may modify x (projection). Returns Ok or trouble.
  using PostStep = std::function<Status(State& x, double t)>;

  explicit OdeIntegrator(const IntegratorOptions& options);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  // Integrates x from t0 to exactly t1 (t1 > t0).
  Status integrate(State& x, double t0, double t1, const Rhs& rhs, const PostStep& post);

  long steps() const { return steps_; }        // accepted steps
  long rejected() const { return rejected_; }  // rejected (adaptive)
  double lastStep() const { return dt_; }      // last accepted (or suggested) step
  double minStepTaken() const { return min_taken_; }
  const IntegratorOptions& options() const { return opt_; }

 private:
  Status rosenbrock(State& x, double t0, double t1, const Rhs& rhs, const PostStep& post);
  struct Impl;
  IntegratorOptions opt_;
  Impl* impl_;
  long steps_ = 0, rejected_ = 0;
  double dt_;
  double min_taken_;
};

}  // namespace apfc

// The analytic constrained plant: ConstrainedDynamics integrated by Boost.Odeint, projected back
// onto {Phi = 0, J qd = 0} after every step.
#pragma once

#include "apfc/constraint/projection.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/sim/integrator.hpp"
#include "apfc/sim/plant.hpp"

namespace apfc {

class AnalyticPlant final : public Plant {
 public:
  AnalyticPlant(ConstrainedDynamics& dynamics, const IntegratorOptions& integrator,
                bool project = true);

  int nq() const override { return n_; }
  int numMultipliers() const override { return dyn_.dim(); }
  Status reset(double t0, const Vector& q0, const Vector& qd0) override;
  Status advance(double dt, const VectorCRef& tau) override;
  double time() const override { return t_; }
  const Vector& q() const override { return q_; }
  const Vector& qd() const override { return qd_; }
  Status multipliers(const VectorCRef& tau, VectorRef lambda) override;
  double constraintResidual() override;
  long steps() const override { return integ_.steps() + scalar_steps_; }
  std::string name() const override { return "analytic"; }

 private:
  // the two-link on its table with RK4: Odeint's RK4 (its stages and sums in its order) written
  // out on the four states, with the scalar solve and projection (the same bits)
  Status advanceScalar(double dt);
  ConstrainedDynamics& dyn_;
  int n_;
  bool project_;
  OdeIntegrator integ_;
  ManifoldProjector projector_;
  double t_ = 0.0;
  Vector q_, qd_, tau_, qdd_, lambda_;
  OdeIntegrator::State x_;
  OdeIntegrator::Rhs rhs_;
  OdeIntegrator::PostStep post_;
  bool scalar_rk4_ = false;
  long scalar_steps_ = 0;
  // the two-link on its table: l_1, l_2, the height; after a projected advanceScalar, the
  // projection's cos, sin of theta_1, theta_2 and Phi at q_ (for multipliers() and the residual)
  double table_[3] = {0, 0, 0}, trig_[4] = {0, 0, 0, 0}, phi_ = 0.0;
  bool at_angles_ = false;
};

}  // namespace apfc

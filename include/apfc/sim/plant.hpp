// The plant interface: what the controller acts on in sampled mode. Back-ends: the analytic
// constrained plant (AnalyticPlant) and independent physics engines (MuJoCo).
#pragma once

#include <string>

#include "apfc/core/types.hpp"

namespace apfc {

class Plant {
 public:
  virtual ~Plant() = default;

  virtual int nq() const = 0;
  // Number of multipliers r reported by multipliers().
  virtual int numMultipliers() const = 0;
  // Sets the state at time t0.
  virtual Status reset(double t0, const Vector& q0, const Vector& qd0) = 0;
  // Advances the plant by dt with the joint torque tau held constant.
  virtual Status advance(double dt, const VectorCRef& tau) = 0;
  virtual double time() const = 0;
  // The true joint state (what ideal encoders would read).
  virtual const Vector& q() const = 0;
  virtual const Vector& qd() const = 0;
  // The true constraint multipliers (contact force) at the current state under torque tau.
  virtual Status multipliers(const VectorCRef& tau, VectorRef lambda) = 0;
  // |Phi(q)|_inf of the current state (0 where the plant has no such notion).
  virtual double constraintResidual() = 0;
  // Integrator steps taken so far.
  virtual long steps() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace apfc

// A MujocoPlant as a sampled controller sees it. The encoders are simulateSampled's alone
// (SimulationOptions::sensor, the scenario's sensor.* keys): the plant reports its true state, and
// this view forwards every call to it unchanged. It stays for callers that still wrap the plant.
#pragma once

#include "apfc/mujoco/mujoco_plant.hpp"

namespace apfc {

class SensedPlant final : public Plant {
 public:
  // plant must outlive the view.
  explicit SensedPlant(MujocoPlant& plant) : p_(plant) {}

  int nq() const override { return p_.nq(); }
  int numMultipliers() const override { return p_.numMultipliers(); }
  Status reset(double t0, const Vector& q0, const Vector& qd0) override {
    return p_.reset(t0, q0, qd0);
  }
  Status advance(double dt, const VectorCRef& tau) override { return p_.advance(dt, tau); }
  double time() const override { return p_.time(); }
  const Vector& q() const override { return p_.q(); }
  const Vector& qd() const override { return p_.qd(); }
  Status multipliers(const VectorCRef& tau, VectorRef lambda) override {
    return p_.multipliers(tau, lambda);
  }
  double constraintResidual() override { return p_.constraintResidual(); }
  long steps() const override { return p_.steps(); }
  std::string name() const override { return p_.name(); }

  MujocoPlant& plant() { return p_; }

 private:
  MujocoPlant& p_;
};

}  // namespace apfc

// A MujocoPlant as a sampled controller sees it: q() and qd() are the encoder readings
// (MujocoPlant::measuredQ/measuredQd, i.e. its JointSensor), everything else is the plant's.
//
// simulateSampled hands plant.q() and plant.qd() to the controller, so running it on a SensedPlant
// makes the controller see measurements only. The log's q and dq columns are then the readings
// too; the true state stays available from the wrapped plant. With the default (ideal) sensor the
// two are the same numbers.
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
  // the readings, not the truth
  const Vector& q() const override { return p_.measuredQ(); }
  const Vector& qd() const override { return p_.measuredQd(); }
  Status multipliers(const VectorCRef& tau, VectorRef lambda) override {
    return p_.multipliers(tau, lambda);
  }
  double constraintResidual() override { return p_.constraintResidual(); }
  long steps() const override { return p_.steps(); }
  std::string name() const override { return p_.name() + "+sensor"; }

  MujocoPlant& plant() { return p_; }

 private:
  MujocoPlant& p_;
};

}  // namespace apfc

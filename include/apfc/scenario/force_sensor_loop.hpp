// Stability of the loop a force sensor closes through a controller's force gain.
//
// A reading one step (continuous) or one sample (sampled) old feeds back through a gain k, with
// the sensor filter's gain a per reading (ForceSensor::filterGain): e_k+1 = (1 - a (1 + k)) e_k,
// stable for a (1 + k) < 2.
#pragma once

#include <string>

#include "apfc/sim/force_sensor.hpp"
#include "apfc/sim/simulation.hpp"

namespace apfc {

struct ForceSensorLoop {
  double k = 0.0;   // loop gain
  double a = 0.0;   // filter gain per reading
  double dt = 0.0;  // reading period [s]
  bool stable() const { return a * (1.0 + k) < 2.0; }
};

// The loop of gain k read every step of sim (its control period in sampled mode, else the rk4
// step or dopri5's largest step) through a sensor of bandwidth sensor.bandwidth.
ForceSensorLoop forceSensorLoop(double k, const ForceSensorParams& sensor,
                                const SimulationOptions& sim);

}  // namespace apfc

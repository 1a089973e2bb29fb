#include "apfc/scenario/force_sensor_loop.hpp"

namespace apfc {

ForceSensorLoop forceSensorLoop(double k, const ForceSensorParams& sensor,
                                const SimulationOptions& so) {
  ForceSensorLoop loop;
  loop.k = k;
  loop.dt = so.mode == SimulationOptions::Mode::Sampled          ? so.control_period
            : so.integrator.kind == IntegratorOptions::Kind::Rk4 ? so.integrator.dt
                                                                 : so.integrator.dt_max;
  loop.a = ForceSensor::filterGain(sensor.bandwidth, loop.dt);
  return loop;
}

}  // namespace apfc

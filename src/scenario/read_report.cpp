// force_sensor.*, report.* and disturbance.*: the small components read after the controller.
#include <filesystem>
#include <sstream>

#include "apfc/core/matrix_checks.hpp"
#include "apfc/scenario/force_sensor_loop.hpp"
#include "component_readers.hpp"

namespace apfc::scenario {

void readForceSensor(const Reader& rd, Scenario& sc) {
  ForceSensorParams& fs = sc.sim.force_sensor;
  fs.bandwidth = rd.unchecked("force_sensor.bandwidth");
  fs.noise_std = rd.unchecked("force_sensor.noise_std");
  fs.bias = rd.unchecked("force_sensor.bias");
  fs.seed = static_cast<std::uint64_t>(rd.integer("force_sensor.seed"));
  // the ranges are ForceSensorParams::validate()'s
  try {
    fs.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const auto colon = what.find(':');
    rd.fail(what.substr(0, colon), what.substr(colon + 2));
  }
  // the loop the sensor closes: through K_F (reduced_state) or K_f (measured multiplier, whose
  // loop gain is K_f when K_f = k I)
  double k = -1.0;
  const char* k_key = "";
  if (sc.controller_type == "reduced_state") {
    k = maxEigenvalue(sc.reduced_state.K_F);
    k_key = "controller.reduced_state.K_F";
  } else if (sc.paper.estimator == MultiplierEstimator::Measured) {
    k = sc.paper.K_f.diagonal().maxCoeff();
    k_key = "controller.K_f";
  }
  if (k < 0.0) return;
  const ForceSensorLoop loop = forceSensorLoop(k, fs, sc.sim);
  if (!loop.stable()) {
    std::ostringstream os;
    os << "the force-sensor loop e_k+1 = (1 - a (1 + k)) e_k is unstable: k = " << k << " ("
       << k_key << "), a = " << loop.a << " (force_sensor.bandwidth " << fs.bandwidth << " Hz over "
       << loop.dt << " s); expected a (1 + k) < 2 (lower the gain or set a "
       << "bandwidth > 0)";
    rd.fail("force_sensor.bandwidth", os.str());
  }
}

void readReport(const Reader& rd, Scenario& sc) {
  if (rd.has("report.t_transient")) {
    sc.t_transient = rd.number("report.t_transient");
    if (!(sc.t_transient < sc.sim.duration))
      rd.fail("report.t_transient", "expected a time < simulation.duration");
  } else {
    rd.record("report.t_transient", 0.5 * sc.sim.duration);
  }
  const std::string cw = rd.string("report.compare_with", "");
  if (!cw.empty()) {
    std::filesystem::path cp(cw);
    if (cp.is_relative()) cp = std::filesystem::path(rd.file()).parent_path() / cp;
    if (!std::filesystem::exists(cp)) rd.fail("report.compare_with", "no such file " + cp.string());
    sc.compare_with = cp.string();
  }
}

void readDisturbance(const Reader& rd, Scenario& sc, const LoadState& ls) {
  DisturbanceParams d;
  const std::string type =
      rd.choice("disturbance.type", {"none", "constant", "sinusoidal", "friction"});
  // the vectors default to zero, sized to the arm
  auto vec = [&](const char* key) {
    const Vector v = rd.has(key) ? rd.vector(key, ls.n) : Vector(Vector::Zero(ls.n));
    rd.recordVector(key, v);
    return v;
  };
  d.amplitude = vec("disturbance.amplitude");
  d.viscous = vec("disturbance.viscous");
  d.coulomb = vec("disturbance.coulomb");
  d.omega = rd.number("disturbance.omega");
  d.coulomb_velocity = rd.number("disturbance.coulomb_velocity");
  using K = DisturbanceParams::Kind;
  d.kind = type == "none"         ? K::None
           : type == "constant"   ? K::Constant
           : type == "sinusoidal" ? K::Sinusoidal
                                  : K::Friction;
  if (d.kind != K::None && sc.plant == "mujoco")
    rd.fail("disturbance.type",
            "the joint disturbance T_d is applied by the analytic plant only; with plant: mujoco "
            "expected none");
  sc.disturbance = std::make_unique<Disturbance>(d);
}

}  // namespace apfc::scenario

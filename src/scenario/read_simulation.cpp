// simulation.*: mode, duration, output and integrator; sensor.*: the joint encoders of sampled
// mode; and the run's size, estimated before anything runs.
#include <cmath>
#include <sstream>

#include "component_readers.hpp"

namespace apfc::scenario {

void readSimulation(const Reader& rd, Scenario& sc) {
  SimulationOptions& s = sc.sim;
  const std::string mode = rd.choice("simulation.mode", {"continuous", "sampled"});
  s.mode =
      mode == "continuous" ? SimulationOptions::Mode::Continuous : SimulationOptions::Mode::Sampled;
  s.duration = rd.number("simulation.duration");
  s.output_dt = rd.number("simulation.output_dt");
  if (s.output_dt > s.duration) rd.fail("simulation.output_dt", "expected <= duration");
  const double rate = rd.number("simulation.control_rate");
  s.control_period = 1.0 / rate;
  if (s.mode == SimulationOptions::Mode::Sampled) {
    const double ratio = s.output_dt / s.control_period;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * std::max(1.0, ratio) || std::round(ratio) < 1)
      rd.fail("simulation.output_dt", "in sampled mode, expected a multiple of 1/control_rate");
  }
  const std::string integ = rd.choice("simulation.integrator", {"rk4", "dopri5", "rosenbrock4"});
  s.integrator.kind = integ == "rk4"      ? IntegratorOptions::Kind::Rk4
                      : integ == "dopri5" ? IntegratorOptions::Kind::Dopri5
                                          : IntegratorOptions::Kind::Rosenbrock4;
  s.integrator.dt = rd.number("simulation.dt");
  s.integrator.abs_tol = rd.number("simulation.abs_tol");
  s.integrator.rel_tol = rd.number("simulation.rel_tol");
  s.integrator.dt_min = rd.number("simulation.dt_min");
  s.integrator.dt_max = rd.number("simulation.dt_max");
  if (s.integrator.kind != IntegratorOptions::Kind::Rk4 &&
      !(s.integrator.dt_min <= s.integrator.dt_max))
    rd.fail(rd.has("simulation.dt_min") ? "simulation.dt_min" : "simulation.dt_max",
            "expected simulation.dt_min (" + fmt(s.integrator.dt_min) + ") <= simulation.dt_max (" +
                fmt(s.integrator.dt_max) + ")");
  s.integrator.max_steps = rd.integer("simulation.max_steps");
  s.project = rd.boolean("simulation.project");
  sc.dynamics.baumgarte_alpha = rd.number("simulation.baumgarte_alpha");
  sc.dynamics.baumgarte_beta = rd.number("simulation.baumgarte_beta");
}

void readJointSensor(const Reader& rd, Scenario& sc) {
  // the ranges are JointSensorParams::violations()'s (all reported at once)
  JointSensorParams& js = sc.sim.sensor;
  js.counts_per_turn = rd.integer("sensor.counts_per_turn", false);
  js.q_noise_std = rd.unchecked("sensor.q_noise_std");
  js.qd_noise_std = rd.unchecked("sensor.qd_noise_std");
  js.velocity = rd.choice("sensor.velocity", {"direct", "difference"}) == "direct"
                    ? JointSensorParams::Velocity::Direct
                    : JointSensorParams::Velocity::Difference;
  js.qd_filter_time_constant = rd.unchecked("sensor.velocity_filter");
  js.delay_samples = static_cast<int>(rd.integer("sensor.delay_samples", false));
  js.seed = static_cast<std::uint64_t>(rd.integer("sensor.seed"));
  std::vector<std::pair<std::string, std::string>> bad;
  for (const auto& v : js.violations()) {
    const auto colon = v.find(':');
    bad.emplace_back(v.substr(0, colon), colon == std::string::npos ? v : v.substr(colon + 2));
  }
  if (!bad.empty()) rd.failAll(bad);
  if (!js.ideal() && sc.sim.mode != SimulationOptions::Mode::Sampled)
    rd.fail("sensor", "a non-ideal joint sensor needs simulation.mode: sampled");
}

namespace {
double ikGridBytes(const Scenario& sc) {
  if (sc.trajectory_type != "task") return 0.0;
  return 16.0 * sc.model->nq() * (std::floor(sc.sim.duration / sc.task_options.grid_dt) + 1.0);
}
}  // namespace

void checkIkGridSize(const Reader& rd, const Scenario& sc) {
  const double bytes = ikGridBytes(sc), limit = rd.number("simulation.limits.max_memory_bytes");
  if (bytes <= limit) return;
  std::ostringstream os;
  os << "the task trajectory's inverse-kinematics grid needs about " << bytes
     << " bytes of memory, over the limit " << limit
     << " (simulation.limits.max_memory_bytes); change simulation.duration or trajectory.grid_dt "
        "or raise simulation.limits.max_memory_bytes";
  rd.fail("simulation.limits.max_memory_bytes", os.str());
}

void checkRunSize(const Reader& rd, const Scenario& sc, double mujoco_timestep) {
  const SimulationOptions& s = sc.sim;
  const double max_steps = rd.number("simulation.limits.max_steps");
  const double max_csv = rd.number("simulation.limits.max_csv_bytes");
  const double max_mem = rd.number("simulation.limits.max_memory_bytes");
  const bool sampled = s.mode == SimulationOptions::Mode::Sampled;
  const bool rk4 = s.integrator.kind == IntegratorOptions::Kind::Rk4;
  // integration steps: the plant's (its step, or dopri5's largest) plus the controller samples
  double step = rk4 ? s.integrator.dt : s.integrator.dt_max;
  const char* step_key = rk4 ? "simulation.dt" : "simulation.dt_max";
  if (mujoco_timestep > 0.0) {
    step = mujoco_timestep;
    step_key = "mujoco.timestep";
  }
  if (sampled) step = std::min(step, s.control_period);
  const double steps = s.duration / step + (sampled ? s.duration / s.control_period : 0.0);
  // output: one row per output_dt; a CSV value is at most 20 bytes ("-1.23456789012e-100,")
  const int n = sc.model->nq(), r = sc.constraint->dim(), l = sc.model->numParameters();
  const double cols = 1.0 + 6.0 * n + 3.0 * r + l + 1.0 + 8.0 * r + 4.0;
  const double rows = std::floor(s.duration / s.output_dt) + 1.0;
  const double csv = rows * cols * 20.0;
  const int rp = r * sc.paper.taylor.p;
  double memory = rows * cols * 8.0 + 8.0 * (double(rp) * rp + double(l) * l + 8.0 * n * n);
  memory += ikGridBytes(sc);  // node positions and spline second derivatives (2 n per node)
  std::vector<std::pair<std::string, std::string>> bad;
  // the analytic plant of sampled mode integrates each sample with steps of at most dt: a dt
  // above the sample would silently run at the sample instead
  if (sampled && rk4 && mujoco_timestep <= 0.0 && s.integrator.dt > s.control_period * (1 + 1e-12))
    bad.emplace_back("simulation.dt", "expected a step <= the control period " +
                                          fmt(s.control_period) + " s in sampled mode, got " +
                                          fmt(s.integrator.dt));
  auto over = [&](const char* what, double v, double limit, const char* limit_key,
                  const std::string& keys) {
    if (v <= limit) return;
    std::ostringstream os;
    os << "the run needs about " << v << " " << what << ", over the limit " << limit << " ("
       << limit_key << "); change " << keys << " or raise " << limit_key;
    bad.emplace_back(limit_key, os.str());
  };
  over("integration steps", steps, max_steps, "simulation.limits.max_steps",
       std::string("simulation.duration or ") + step_key);
  over("bytes of trajectory.csv", csv, max_csv, "simulation.limits.max_csv_bytes",
       "simulation.duration or simulation.output_dt");
  over("bytes of memory", memory, max_mem, "simulation.limits.max_memory_bytes",
       sc.trajectory_type == "task"
           ? "simulation.duration, simulation.output_dt or trajectory.grid_dt"
           : "simulation.duration or simulation.output_dt");
  // the time grid itself: t0 + k dt must still advance in double precision
  if (s.t0 + s.duration == s.t0 || s.duration / step > 9e15)
    bad.emplace_back("simulation.duration", "expected a duration that the step " + fmt(step) +
                                                " s can resolve in double precision");
  if (!bad.empty()) rd.failAll(bad);
}

}  // namespace apfc::scenario

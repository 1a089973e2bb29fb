// Shared helpers of the MuJoCo plant tests: model paths, the paper scenario in sampled mode, one
// closed-loop run on a given plant, log reductions.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "apfc/mujoco/mujoco_plant.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/sim/simulation.hpp"

namespace apfc::mujoco_test {

inline std::string modelPath(const std::string& file) {
  return std::string(APFC_MODELS_DIR) + "/" + file;
}

// The paper's section V scenario, sampled at 1 kHz (scenarios/paper_2link.yaml).
inline std::unique_ptr<Scenario> paperScenario(std::vector<std::string> overrides = {}) {
  overrides.push_back("simulation.mode=sampled");
  return loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link.yaml", overrides);
}

// The two-link models: unilateral table (two_link.xml) or bilateral plane (two_link_bilateral.xml).
inline MujocoPlantOptions twoLinkOptions(bool bilateral) {
  MujocoPlantOptions o;
  o.model = modelPath(bilateral ? "two_link_bilateral.xml" : "two_link.xml");
  if (bilateral) o.equality = "plane";
  return o;
}

// The scenario's controller and reference on plant, in sampled mode (duration < 0: the scenario's),
// the controller reading the joints through sensor (default: ideal encoders).
inline SimulationResult runPaper(const Scenario& sc, Plant& plant, double duration = -1.0,
                                 const JointSensorParams& sensor = JointSensorParams{}) {
  auto reference = sc.makeReference();
  auto controller = sc.makeController();
  SimulationOptions opt = sc.sim;
  if (duration > 0.0) opt.duration = duration;
  opt.sensor = sensor;
  return simulateSampled(plant, *controller, *reference, sc.ref_template, sc.q0, sc.qd0, opt);
}

// max |log[col]| over the rows with t >= t_from
inline double maxAbs(const TrajectoryLog& log, const std::string& col, double t_from = 0.0) {
  const int c = log.column(col);
  double m = 0.0;
  for (long k = 0; k < log.numRows(); ++k)
    if (log.at(k, 0) >= t_from) m = std::max(m, std::abs(log.at(k, c)));
  return m;
}

// max |log[a] - log[b]| over the rows with t >= t_from
inline double maxAbsDiff(const TrajectoryLog& log, const std::string& a, const std::string& b,
                         double t_from = 0.0) {
  const int ca = log.column(a), cb = log.column(b);
  double m = 0.0;
  for (long k = 0; k < log.numRows(); ++k)
    if (log.at(k, 0) >= t_from) m = std::max(m, std::abs(log.at(k, ca) - log.at(k, cb)));
  return m;
}

// mean of log[col] over the rows with t >= t_from
inline double mean(const TrajectoryLog& log, const std::string& col, double t_from) {
  const int c = log.column(col);
  double s = 0.0;
  long n = 0;
  for (long k = 0; k < log.numRows(); ++k)
    if (log.at(k, 0) >= t_from) {
      s += log.at(k, c);
      ++n;
    }
  return n > 0 ? s / static_cast<double>(n) : 0.0;
}

}  // namespace apfc::mujoco_test

// One reader per component of a scenario file (private to src/scenario), called by loadScenario
// in this order; each reads its keys through the generic Reader and configures its part of the
// Scenario. Ranges come from the key table, or from the component's own validate().
#pragma once

#include <memory>

#include "apfc/scenario/scenario.hpp"
#include "yaml_reader.hpp"

#ifdef APFC_HAVE_URDF
#include "apfc/model/rbd/chain.hpp"
#endif

namespace apfc::scenario {

// What the readers pass on to the ones after them.
struct LoadState {
#ifdef APFC_HAVE_URDF
  std::shared_ptr<const rbd::Chain> chain;  // robot.type urdf
#endif
  int n = 0, r = 0, l = 0;  // joints, multipliers, parameters
};

void readRobot(const Reader& rd, Scenario& sc, LoadState& ls);              // robot.*
void readConstraint(const Reader& rd, Scenario& sc, LoadState& ls);         // constraint.*
void readTrajectory(const Reader& rd, Scenario& sc, const LoadState& ls);   // trajectory.*
void readForce(const Reader& rd, Scenario& sc, const LoadState& ls);        // force.*
void readSimulation(const Reader& rd, Scenario& sc);                        // simulation.*
void readJointSensor(const Reader& rd, Scenario& sc);                       // sensor.*
void readInitial(const Reader& rd, Scenario& sc, const LoadState& ls);      // initial.*
void readController(const Reader& rd, Scenario& sc, const LoadState& ls);   // controller.*
void readMujoco(const Reader& rd, Scenario& sc, const LoadState& ls);       // plant, mujoco.*
void readPayload(const Reader& rd, Scenario& sc);                           // payload.*
void readPhases(const Reader& rd, Scenario& sc, const LoadState& ls);       // phases, task.*
void readForceSensor(const Reader& rd, Scenario& sc);                       // force_sensor.*
void readReport(const Reader& rd, Scenario& sc);                            // report.*
void readDisturbance(const Reader& rd, Scenario& sc, const LoadState& ls);  // disturbance.*
// The run's size estimated up front (steps, output rows, memory) against simulation.limits.*;
// mujoco_timestep: the MuJoCo step when the plant is MuJoCo (else <= 0).
void checkRunSize(const Reader& rd, const Scenario& sc, double mujoco_timestep);
// The memory of a task trajectory's IK grid (16 n bytes per node), against
// simulation.limits.max_memory_bytes, before the grid is built (checkRunSize counts it again in
// the total).
void checkIkGridSize(const Reader& rd, const Scenario& sc);

// controller.tuning and the gains it designs (read_tuning.cpp); called by readController once
// theta_hat0 and the laws are known.
void readGains(const Reader& rd, Scenario& sc, const LoadState& ls);

}  // namespace apfc::scenario

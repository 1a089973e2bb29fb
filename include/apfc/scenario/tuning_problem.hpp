// The tuning problem of a scenario (control/tuning.hpp): what `controller.tuning: auto` and
// `apfc tune` design the gains from.
#pragma once

#include <nlohmann/json.hpp>

#include "apfc/control/tuning.hpp"
#include "apfc/scenario/scenario.hpp"

namespace apfc {

// The model at controller.theta_hat0, the constraint, q0, the motion reference sampled every
// 10 ms over the run, the control period of sampled mode (simulation.control_rate), rho = rho_f
// and delta = |theta_hat0 - theta| / |theta|. Needs the scenario's robot, constraint, trajectory,
// simulation, initial state and theta_hat0. Allocates; throws std::invalid_argument when the
// reference fails.
TuningProblem scenarioTuningProblem(const Scenario& s);

// The observability floor of the run (estimation/observability_floor.hpp) on the scenario's
// reference and initial error, as {"force_error_floor": N, "force_error_floor_cutoff": sigma_c,
// "force_error_floor_unidentified": count}; the encoder noise is sensor.q_noise_std, else 1e-6
// rad, the filter the composite law's. Null entries when it cannot be computed.
nlohmann::json forceErrorFloorJson(const Scenario& s);

}  // namespace apfc

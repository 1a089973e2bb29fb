// `apfc tune SCENARIO`: the gains designed from the model (control/tuning.hpp) for a loaded
// scenario, printed as YAML to paste into its controller block, with the margins as comments.
// Registration in main.cpp (two lines):
//   auto* tune = app.add_subcommand("tune", "Print gains designed from the model as YAML");
//   tune->add_option("scenario", ...); ... if (*tune) return apfc::cli::tuneCommand(*loadScenario(f), std::cout);
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "apfc/control/tuning.hpp"
#include "apfc/scenario/scenario.hpp"

namespace apfc::cli {

// The tuning problem of a scenario: its model at controller.theta_hat0, its constraint, q0, the
// motion reference sampled every 10 ms over the run, the control period of sampled mode,
// rho = rho_f, delta = |theta_hat0 - theta| / |theta| relative. Allocates.
TuningProblem tuningProblem(const Scenario& s);

// The YAML text of a design, indented to paste into a controller block: K_v, P, eps_min, Gamma1
// and, for a composite law, composite {gain, filter_bandwidth, metric, forgetting, cutoff,
// cutoff_start, cutoff_time}, at full precision (pasted back, the run's gains are the same
// doubles); the margins as comments.
std::string tuningYaml(const TuningResult& t, bool composite = true);

// Designs the gains of s and prints them to out; 0 on success, 2 when the design fails (message on
// stderr, one line).
int tuneCommand(const Scenario& s, std::ostream& out);

}  // namespace apfc::cli

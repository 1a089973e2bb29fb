// One scenario run end to end: simulate, compute the metrics, and write the result files.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "apfc/scenario/scenario.hpp"
#include "apfc/sim/metrics.hpp"

namespace apfc {

struct RunOutput {
  SimulationResult result;
  RunMetrics metrics;
  nlohmann::json summary;  // scenario values, metrics, run statistics
};

// Runs the scenario in its mode (continuous or sampled) on its plant.
RunOutput runScenario(const Scenario& scenario, const std::function<void(double)>& progress = {});

// The metrics as JSON (keys as in RunMetrics).
nlohmann::json metricsJson(const RunMetrics& m);

// Writes the log as CSV (header line, then one row per output instant).
void writeCsv(const TrajectoryLog& log, const std::string& path);
// Writes text to path through a temporary file and a rename (no half-written file).
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace apfc

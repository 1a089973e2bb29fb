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

// Runs the scenario in its mode (continuous or sampled) on its plant. Without a sink the log is
// kept in result.log (library callers, the Python bindings); with one, each row goes to the sink
// as it is made and result.log keeps none (numRows() still counts them): `apfc run` streams its
// CSV (CsvSink). The metrics are the same either way. progress: the fraction of the simulated
// time done.
RunOutput runScenario(const Scenario& scenario, const std::function<void(double)>& progress = {},
                      LogSink* sink = nullptr);

// The metrics as JSON (keys as in RunMetrics).
nlohmann::json metricsJson(const RunMetrics& m);

// Writes the kept log as CSV (header line, then one row per output instant).
void writeCsv(const TrajectoryLog& log, const std::string& path);
// Writes text to path through a temporary file and a rename (no half-written file).
void writeFileAtomically(const std::string& path, const std::string& text);
// Renames a complete temporary file onto path; on failure removes it and throws
// std::runtime_error naming path.
void moveIntoPlace(const std::string& tmp, const std::string& path);

}  // namespace apfc

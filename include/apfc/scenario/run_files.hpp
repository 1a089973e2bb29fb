// A run's result files in a directory: trajectory.csv, tool_path.csv (a scenario with a tool
// point) and summary.json, and with a comparison run its compare/trajectory.csv and
// compare/summary.json (the files of `apfc run` besides figures and the report).
#pragma once

#include <string>

#include "apfc/scenario/run.hpp"

namespace apfc {

// Writes run of scenario (may be null: no tool path) and compare (when not null) into dir, which must exist. Each file is
// written through a temporary file and a rename. Throws std::runtime_error naming the file on
// failure.
void writeRunFiles(const Scenario* scenario, const RunOutput& run, const RunOutput* compare,
                   const std::string& dir, bool csv = true);

}  // namespace apfc

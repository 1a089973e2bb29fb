// The data of a report page, read from run directories: decimated time series per column group,
// the arm's animation frames (joint frames by the scenario's robot model, rebuilt from
// summary.json) and the summaries. Built as JSON for the page's script (web/src/main.js).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apfc/scenario/scenario.hpp"

namespace apfc::cli::report {

// A CSV of numbers with a header line, by column.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  // Column index or -1.
  int find(const std::string& name) const;
  size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
};

// Reads path; throws std::runtime_error "PATH:LINE: what" on a malformed file.
Csv readCsv(const std::string& path);

// One run directory: its name, summary.json and trajectory.csv.
struct RunInput {
  std::string name, dir;
  nlohmann::json summary;
  Csv csv;
};

// Reads RUN_DIR/summary.json and RUN_DIR/trajectory.csv; throws std::runtime_error.
RunInput readRun(const std::string& dir, const std::string& name);

// The scenario of a run rebuilt from summary.json's values (the plant taken analytic: only the
// robot and the constraint are needed). nullptr and why when it cannot be.
std::unique_ptr<Scenario> rebuildScenario(const RunInput& run, std::string& why);

// The page data for runs (one: `apfc run`; several: `apfc compare`).
nlohmann::json reportData(const std::vector<RunInput>& runs, const std::string& title,
                          const std::string& subtitle);

}  // namespace apfc::cli::report

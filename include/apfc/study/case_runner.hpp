// Runs independent scenario cases on a pool of threads and writes each one's result files.
//
// Every case is loaded from the base file with its own overrides (a fresh Scenario, fresh model,
// controller and plant per case; nothing is shared between threads), so the files are identical
// to a serial run's, whatever the number of threads.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apfc/scenario/scenario.hpp"
#include "apfc/study/study.hpp"

namespace apfc::study {

struct CaseRunOptions {
  std::string base;               // base scenario file
  std::vector<std::string> sets;  // user overrides, applied before each case's own
  int jobs = 1;                   // threads, >= 1
  bool write_csv = false;         // also write trajectory.csv per case
  // Called (from the calling thread's lock) after each case with (done, total).
  std::function<void(int, int)> progress;
};

// The overrides of one case: the user's, then the case's.
std::vector<std::string> caseOverrides(const CaseRunOptions& opt, const StudyCase& c);

// Loads every case's scenario (validation before anything runs). Throws ScenarioError naming the
// case on bad input.
std::vector<std::unique_ptr<Scenario>> loadCases(const CaseRunOptions& opt,
                                                 const std::vector<StudyCase>& cases);

// Runs the loaded cases on opt.jobs threads; case i's summary.json (and trajectory.csv) go to
// dirs[i] (created; summary.json written last and atomically, so its presence marks a complete
// case). A numerically failed run is a result: its summary.json records the status and error.
// Returns the number of failed runs. Throws std::runtime_error if a file cannot be written.
int runCases(const std::vector<std::unique_ptr<Scenario>>& scenarios,
             const std::vector<std::string>& dirs, const CaseRunOptions& opt);

}  // namespace apfc::study

// `apfc compare` (registered controllers side by side on one scenario) and `apfc study` (a named
// parameter sweep on a thread pool, or listed as independent commands for GNU parallel / Slurm).
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace apfc::cli {

struct CompareRequest {
  std::string scenario, out, controllers;
  std::vector<std::string> sets;
  int jobs = 0;  // 0: one per hardware thread
  bool no_figures = false, quiet = false, report = false;
};

struct StudyRequest {
  std::string name, out, scenario, controllers, shard;
  std::vector<std::string> sets;
  int jobs = 0;
  bool list = false, collect = false, csv = false, no_figures = false, quiet = false;
};

void addCompareCommand(CLI::App& app, CompareRequest& req);
void addStudyCommand(CLI::App& app, StudyRequest& req);
// Exit status as `apfc run`: 0 success (failed runs are rows of the table), 2 bad input, 4 output
// failure.
int compareCommand(const CompareRequest& req);
int studyCommand(const StudyRequest& req);

}  // namespace apfc::cli

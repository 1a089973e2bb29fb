// `apfc run`: one scenario simulated, its CSV streamed into a staging folder of --out, then the
// summary and the figures; the results move into --out only when the simulation succeeded.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace apfc::cli {

struct RunRequest {
  std::string file, out;
  std::vector<std::string> sets;
  bool no_figures = false, no_csv = false, keep_failed = false, quiet = false, report = false;
};

// The `run` subcommand and its options, filling req when parsed.
CLI::App* addRunCommand(CLI::App& app, RunRequest& req);

// Exit status: 0 success, 2 bad input, 3 numerical failure, 4 output failure (the output
// directory unwritable, a result name taken by a directory, or the figures failed: then the CSV
// and summary are written and the message says so).
int runCommand(const RunRequest& req);

}  // namespace apfc::cli

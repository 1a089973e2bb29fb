// `apfc model`: the dynamics of a URDF chain at one state, as JSON, for checking a URDF against
// another tool.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace apfc::cli {

struct ModelRequest {
  std::string urdf, base, tip;
  std::vector<double> gravity{0.0, 0.0, -9.81};
  std::vector<double> q, qd, qdd;
};

// The `model` subcommand and its options, filling req when parsed.
CLI::App* addModelCommand(CLI::App& app, ModelRequest& req);

// Prints the JSON to stdout; returns the exit status (2 on bad input: a URDF that does not load,
// a vector of the wrong length or with a NaN or infinite entry).
int modelCommand(const ModelRequest& req);

}  // namespace apfc::cli

// `apfc model`: the dynamics of a URDF chain at one state, as JSON, for checking a URDF against
// another tool.
#pragma once

#include <string>
#include <vector>

namespace apfc::cli {

struct ModelRequest {
  std::string urdf, base, tip;
  std::vector<double> gravity{0.0, 0.0, -9.81};
  std::vector<double> q, qd, qdd;
};

// Prints the JSON to stdout; returns the exit status (2 on bad input).
int modelCommand(const ModelRequest& req);

}  // namespace apfc::cli

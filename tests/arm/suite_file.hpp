// The random-arm suite's scenario file of one seed (tests/arm/random_arm_suite.cpp writes the same
// text): the arm's URDF and scenario written under the temporary directory's folder `folder`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "apfc/model/rbd/random_chain.hpp"

namespace apfc {

inline std::string suiteFile(std::uint64_t seed, const std::string& folder) {
  const rbd::RandomArm arm = rbd::randomArm(seed);
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  const std::string stem = "arm_" + std::to_string(seed);
  std::ofstream(dir / (stem + ".urdf")) << arm.urdf;
  const std::string file = (dir / (stem + ".yaml")).string();
  std::ofstream(file) << arm.scenarioYaml(stem + ".urdf")
                      << "  adaptation: natural_composite\n  theta_hat0_scale: 0.8\ninitial:\n  "
                         "from_reference: true\nsimulation:\n  mode: sampled\n  control_rate: "
                         "1000\n  duration: 8\n  output_dt: 0.002\nreport:\n  t_transient: 2.0\n";
  return file;
}

}  // namespace apfc

// scenarios/iiwa14_table_sensorless_mujoco.yaml (no gain named, every parameter 20 % low, the
// joint terms included) with joint damping, dry friction and armature in MuJoCo and the same terms
// in the controller's model (issue 11, items 3 and 7): its second-half force error comes within
// 0.3 N of the same file on the analytic plant, and both hold the observability floor + 5 % of
// lambda_d. MuJoCo's dry friction (frictionloss, set-valued at rest) costs 0.04 N against the same
// run without it, whose Coulomb start of 1e-6 (a placeholder) diverged under the design's former
// joint-term rule.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apfc/scenario/run.hpp"
#include "mujoco_test_support.hpp"

namespace apfc::mujoco_test {
namespace {

const std::string kFile =
    std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless_mujoco.yaml";

struct ForceError {
  double max_second_half = 0.0;  // max |lambda - lambda_d| over t >= 4 s [N]
  double floor = 0.0;            // metrics.force_error_floor [N]
  double tracking = 0.0;         // max |q - q_d| over the last quarter [rad]
};

ForceError run(const std::string& file, std::vector<std::string> overrides = {}) {
  overrides.push_back("report.compare_with=null");
  const auto sc = loadScenario(file, overrides);
  const RunOutput o = runScenario(*sc);
  EXPECT_TRUE(o.result.ok()) << o.result.message;
  ForceError e;
  e.max_second_half = o.metrics.max_force_err_second_half;
  e.floor = o.summary["metrics"]["force_error_floor"].get<double>();
  e.tracking = o.metrics.max_pos_err_last_quarter;
  return e;
}

// The same file on the analytic plant: plant analytic, no mujoco section, robot.urdf absolute.
std::string analyticCopy() {
  YAML::Node y = YAML::LoadFile(kFile);
  y.remove("mujoco");
  y["plant"] = "analytic";
  const std::filesystem::path dir = std::filesystem::path(kFile).parent_path();
  y["robot"]["urdf"] = (dir / y["robot"]["urdf"].as<std::string>()).lexically_normal().string();
  y["name"] = "iiwa14_table_sensorless_analytic";
  const auto out = std::filesystem::temp_directory_path() / "apfc_mjdyn_iiwa_analytic.yaml";
  std::ofstream(out) << YAML::Dump(y) << "\n";
  return out.string();
}

// frictionloss 0 in MuJoCo (robot.urdf without <dynamics friction>) and a Coulomb level of ~0 in
// the controller's start (the natural law needs every joint term > 0); the gains designed again
std::vector<std::string> withoutDryFriction() {
  const auto sc = loadScenario(kFile);
  Vector th = sc->paper.theta_hat0;
  const int n = sc->model->nq(), l0 = static_cast<int>(th.size()) - 3 * n;
  for (int k = 0; k < n; ++k) th[l0 + 3 * k + 1] = 1e-6;
  std::ostringstream theta;
  theta.precision(17);
  theta << "controller.theta_hat0=[";
  for (int i = 0; i < th.size(); ++i) theta << (i ? ", " : "") << th[i];
  theta << "]";
  return {"robot.urdf=../models/iiwa14.urdf", "controller.theta_hat0_scale=null", theta.str()};
}

TEST(MujocoJointDynamicsTask, ForceErrorMatchesTheAnalyticPlantAndTheFloor) {
  const ForceError mj = run(kFile);
  const std::string copy = analyticCopy();
  const ForceError an = run(copy);
  std::filesystem::remove(copy);
  const ForceError dry0 = run(kFile, withoutDryFriction());
  std::cout << "[ info ] iiwa sensorless, joint dynamics on both plants: second-half max "
               "|lambda - lambda_d| MuJoCo "
            << mj.max_second_half << " N, analytic " << an.max_second_half << " N; floor "
            << mj.floor << " N; tracking " << mj.tracking << " / " << an.tracking
            << " rad; MuJoCo without dry friction " << dry0.max_second_half << " N (it costs "
            << mj.max_second_half - dry0.max_second_half << " N)\n";
  // measured: MuJoCo 0.430 N, analytic 0.444 N, floor 0.1045 N, tracking 1.9e-4 / 1.4e-4 rad;
  // without dry friction 0.392 N, so dry friction costs 0.038 N (with the 5 ms table and the
  // composite filter's inputs as ramps over the coming sample: 0.727 / 0.462 / 0.494 N)
  EXPECT_LE(std::abs(mj.max_second_half - an.max_second_half), 0.3);
  EXPECT_LE(an.max_second_half, an.floor + 0.05 * 10.0);
  EXPECT_LE(mj.max_second_half, mj.floor + 0.05 * 10.0);
  EXPECT_LT(mj.tracking, 1e-3);
  EXPECT_LT(an.tracking, 1e-3);
  EXPECT_LE(dry0.max_second_half, dry0.floor + 0.05 * 10.0);
  EXPECT_LT(dry0.tracking, 1e-3);
  EXPECT_LT(std::abs(mj.max_second_half - dry0.max_second_half), 0.3);
}

}  // namespace
}  // namespace apfc::mujoco_test

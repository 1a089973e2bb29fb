// ArmGeometry (the report's animation, the Cartesian metrics): joint frames, the tool point and
// the Cartesian contact force of the paper's two-link arm and of the iiwa on its table.
#include "apfc/scenario/arm_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace apfc;

namespace {
std::unique_ptr<Scenario> load(const char* name) {
  return loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/" + name);
}
}  // namespace

TEST(ArmGeometry, TwoLinkFramesToolAndForce) {
  auto sc = load("paper_2link.yaml");
  ArmGeometry geo(*sc);
  EXPECT_TRUE(geo.planarModel());
  const Eigen::Vector2d q(0.3, -0.6);
  const auto pts = geo.points(q);
  ASSERT_EQ(pts.size(), 3u);  // base, elbow, tool
  EXPECT_NEAR(pts[1].x(), std::cos(0.3), 1e-12);
  EXPECT_NEAR(pts[1].y(), std::sin(0.3), 1e-12);
  EXPECT_NEAR(pts[2].x(), std::cos(0.3) + std::cos(-0.3), 1e-12);
  EXPECT_NEAR(pts[2].y(), std::sin(0.3) + std::sin(-0.3), 1e-12);
  // eq. 61: Phi = y of the tool, so J^T lambda is the torque of lambda along +y at the tool
  const Eigen::Vector3d F = geo.force(q, Eigen::VectorXd::Constant(1, 6.0));
  EXPECT_NEAR(F.x(), 0.0, 1e-6);
  EXPECT_NEAR(F.y(), 6.0, 1e-6);
  EXPECT_NEAR(F.z(), 0.0, 1e-12);
}

TEST(ArmGeometry, IiwaForceIsLambdaAlongThePlaneNormal) {
  auto sc = load("iiwa14_table_sensorless.yaml");
  ArmGeometry geo(*sc);
  EXPECT_FALSE(geo.planarModel());
  const auto pts = geo.points(sc->q0);
  EXPECT_GE(pts.size(), 9u);  // base, 7 joint frames, flange / tool
  const Eigen::Vector3d tool = geo.tool(sc->q0);
  EXPECT_NEAR((pts.back() - tool).norm(), 0.0, 1e-12);
  EXPECT_NEAR(tool.z(), 0.30, 1e-6);  // starts on the table
  const Eigen::Vector3d F = geo.force(sc->q0, Eigen::VectorXd::Constant(1, 10.0));
  EXPECT_NEAR((F - Eigen::Vector3d(0, 0, -10.0)).norm(), 0.0, 1e-5);  // lambda times the normal
}

TEST(ArmGeometry, CartesianMetricsSeeAToolOffset) {
  auto sc = load("paper_2link.yaml");
  // two rows: the arm at its desired pose, then q1 off by 1 mrad; lambda = lambda_d = 6 N
  std::vector<std::string> cols{"t", "q_1", "q_2", "qd_1", "qd_2", "lambda_1", "lambda_d_1"};
  std::vector<std::vector<double>> v{{0.0, 1.0},   {0.2, 0.201}, {-0.4, -0.4}, {0.2, 0.2},
                                     {-0.4, -0.4}, {6.0, 7.0},   {6.0, 6.0}};
  const auto m = cartesianMetrics(*sc, cols, v, 0.0);
  ASSERT_TRUE(m.is_object());
  // the tool moves by about |J col 1| * 1 mrad
  const double d =
      1e-3 * std::hypot(std::sin(0.2) + std::sin(-0.2), std::cos(0.2) + std::cos(-0.2));
  EXPECT_NEAR(m["max_tool_error_mm"].get<double>(), 1e3 * d, 2e-3);
  EXPECT_NEAR(m["mean_normal_force_N"].get<double>(), 6.5, 1e-4);
  EXPECT_NEAR(m["max_normal_force_error_N"].get<double>(), 1.0, 1e-4);
}

// The natural law behind the ParameterAdaptation interface (natural_adaptation_law.hpp): its rate
// and sampled step are the kernel's (natural_adaptation.hpp) for the same gradient, the step keeps
// M(theta_hat) positive definite at any step size, and in the loop it replaces the inertia floor
// on the iiwa case that reached NaN without it (scenarios/iiwa14_table_sensorless_hand.yaml).
#include "apfc/control/natural_adaptation_law.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/natural_adaptation.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/urdf/urdf_loader.hpp"

namespace apfc {
namespace {

struct Iiwa {
  Iiwa() {
    chain = std::make_shared<const rbd::Chain>(urdf::loadChainFromUrdf(
        std::string(APFC_MODELS_DIR) + "/iiwa14.urdf", "base", "iiwa_link_ee"));
    rbd::ChainRobotModelOptions opt;
    opt.parameterisation = rbd::Parameterisation::Full;
    model = std::make_unique<rbd::ChainRobotModel>(chain, Eigen::Vector3d(0, 0, -9.81), opt);
    plane = std::make_unique<TaskPlaneConstraint>(chain, Eigen::Vector3d(0, 0, -1), -0.3);
  }
  std::shared_ptr<const rbd::Chain> chain;
  std::unique_ptr<rbd::ChainRobotModel> model;
  std::unique_ptr<TaskPlaneConstraint> plane;
};

TEST(NaturalAdaptationLaw, StepIsTheKernelsExponentialMap) {
  const Iiwa a;
  const int n = a.model->nq(), l = a.model->numParameters();
  int links = 0, extra = 0;
  naturalLayout(*a.model, links, extra);
  ASSERT_EQ(links, 7);
  ASSERT_EQ(extra, 0);
  const Vector theta0 = 0.8 * a.model->parameters();
  const Vector gamma = Vector::LinSpaced(links, 0.5, 2.0);
  NaturalAdaptationLaw law(*a.model, *a.plane, theta0, gamma, nullptr);
  NaturalAdaptation kernel({links, extra, gamma, 0.0}, n);

  Eigen::MatrixXd Y = Eigen::MatrixXd::Random(n, l);
  const Vector xb2 = Vector::Random(n), q = Vector::Zero(n), tau = Vector::Zero(n);
  const AdaptationPoint ap{0.0, q, q, Y, xb2, tau};
  Vector x = theta0, xdot(l);
  const JointStart start{theta0, q, q, false};
  law.initialState(0.0, start, x);
  ASSERT_EQ(law.rate(ap, x, xdot), Status::Ok);

  Vector z(l), zdot(l), g = Y.transpose() * xb2, th(l);
  kernel.initialState(theta0, z);
  ASSERT_EQ(kernel.rate(z, g, zdot), Status::Ok);
  // the rate: the kernel's J_dot mapped to the parameters (a linear map)
  kernel.theta(z + 1e-3 * zdot, th);
  const double scale = xdot.norm();
  EXPECT_LT((1e3 * (th - theta0) - xdot).norm(), 1e-9 * scale);
  // the step, small and huge
  for (double h : {1e-3, 10.0}) {
    Vector xs = x, zs = z;
    law.advance(h, xdot, xs);
    ASSERT_EQ(kernel.advance(h, zs, g), Status::Ok);
    kernel.theta(zs, th);
    EXPECT_LT((xs - th).norm(), 1e-8 * th.norm()) << h;
  }
}

TEST(NaturalAdaptationLaw, EveryStepKeepsTheInertiaPositiveDefinite) {
  // random tracking signals at step sizes from the loop's to 1e4 times it
  const Iiwa a;
  const int n = a.model->nq(), l = a.model->numParameters();
  const Vector theta0 = 0.8 * a.model->parameters();
  NaturalAdaptationLaw law(*a.model, *a.plane, theta0, Vector::Constant(7, 1.0), nullptr);
  auto data = a.model->createData();
  Vector x(l), xdot(l), q = Vector::Zero(n), tau = Vector::Zero(n);
  const JointStart start{theta0, q, q, false};
  law.initialState(0.0, start, x);
  Matrix M(n, n);
  double worst = 1e300;
  const double steps[] = {1e-3, 1e-1, 10.0};
  for (int k = 0; k < 60; ++k) {
    const Eigen::MatrixXd Y = Eigen::MatrixXd::Random(n, l);
    const Vector xb2 = Vector::Random(n);
    q = Vector::Random(n);
    const AdaptationPoint ap{0.01 * k, q, q, Y, xb2, tau};
    ASSERT_EQ(law.rate(ap, x, xdot), Status::Ok);
    law.advance(steps[k % 3], xdot, x);
    ASSERT_TRUE(x.allFinite()) << k;
    a.model->mass(x, q, *data, M);
    worst = std::min(worst, Eigen::SelfAdjointEigenSolver<Matrix>(M).eigenvalues().minCoeff());
  }
  EXPECT_GT(worst, 0.0);
}

// the shipped iiwa sensorless task (1 s of it) with the given overrides
RunOutput runIiwa(std::vector<std::string> sets, double duration = 1.0) {
  sets.push_back("simulation.duration=" + std::to_string(duration));
  const auto sc = loadScenario(
      std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless_hand.yaml", sets);
  return runScenario(*sc);
}

TEST(NaturalAdaptationLaw, ReplacesTheInertiaFloorOnTheIiwa) {
  // the composite gradient law with a uniform Gamma1 and no floor: M_hat indefinite within 50 ms
  // (before failures named their cause: "NaN or Inf")
  const std::vector<std::string> uniform = {"controller.inertia_floor=0", "controller.Gamma1=10"};
  const RunOutput bare = runIiwa(uniform);
  std::printf("composite, Gamma1 = 10, no floor: %s\n", bare.result.message.c_str());
  EXPECT_EQ(bare.result.status, Status::IndefiniteInertia);
  EXPECT_NE(bare.result.message.find("lambda_min = -"), std::string::npos);
  // the same gain on the natural composite law (full parameters, gamma = 10 m_hat^2 per link)
  std::vector<std::string> nat_sets = uniform;
  for (const char* s : {"robot.parameterization=full", "controller.adaptation=natural_composite"})
    nat_sets.emplace_back(s);
  const RunOutput nat = runIiwa(nat_sets);
  std::printf("natural composite, Gamma1 = 10, no floor: %s; second-half force error %.3g N\n",
              toString(nat.result.status), nat.metrics.max_force_err_second_half);
  EXPECT_EQ(nat.result.status, Status::Ok) << nat.result.message;
}

TEST(NaturalAdaptationLaw, HoldsTheForceBetterThanTheFloorOnTheIiwa) {
  // 4 s of the shipped task: the composite law with the floor and the file's hand Gamma1 (base
  // parameters), against the natural composite law on the full parameters without a floor,
  // gamma = 2 (the file's Gamma1_i = 2 / theta_hat0_i^2 along each link's mass)
  const RunOutput floor = runIiwa({}, 4.0);
  const RunOutput nat = runIiwa({"robot.parameterization=full", "controller.inertia_floor=0",
                                 "controller.adaptation=natural_composite", "controller.Gamma1=1",
                                 "controller.natural.gamma=2"},
                                4.0);
  ASSERT_EQ(floor.result.status, Status::Ok) << floor.result.message;
  ASSERT_EQ(nat.result.status, Status::Ok) << nat.result.message;
  std::printf(
      "4 s: natural composite %.3g N, %.3g rad; composite with the floor %.3g N, %.3g rad\n",
      nat.metrics.max_force_err_second_half, nat.metrics.max_pos_err_last_quarter,
      floor.metrics.max_force_err_second_half, floor.metrics.max_pos_err_last_quarter);
  EXPECT_LE(nat.metrics.max_force_err_second_half, floor.metrics.max_force_err_second_half);
  // tracking within the suite's criterion (at 4 s the two are alike: 6.9e-4 and 5.7e-4 rad)
  EXPECT_LT(nat.metrics.max_pos_err_last_quarter, 1e-3);
}

}  // namespace
}  // namespace apfc

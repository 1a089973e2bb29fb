// ChainRobotModel: the RobotModel interface over a chain in the full and base parameterisations,
// with and without friction, agrees with the recursions and keeps the regressor identity.
#include "apfc/model/rbd/chain_robot_model.hpp"

#include <gtest/gtest.h>

#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

using Case = std::tuple<std::string, Parameterisation, bool>;

class ChainModel : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    model_ = loadCase(std::get<0>(GetParam()));
    ChainRobotModelOptions options;
    options.parameterisation = std::get<1>(GetParam());
    options.friction = std::get<2>(GetParam());
    robot_ = std::make_unique<ChainRobotModel>(model_.chain, model_.gravity, options);
  }
  ModelCase model_;
  std::unique_ptr<ChainRobotModel> robot_;
};

TEST_P(ChainModel, SizesAndNames) {
  const int n = model_.chain->nq();
  EXPECT_EQ(robot_->nq(), n);
  EXPECT_EQ(robot_->parameters().size(), robot_->numParameters());
  EXPECT_EQ(static_cast<int>(robot_->parameterNames().size()), robot_->numParameters());
  if (std::get<1>(GetParam()) == Parameterisation::Full) {
    EXPECT_EQ(robot_->numParameters(), (std::get<2>(GetParam()) ? 12 : 10) * n);
    EXPECT_EQ((robot_->parameters().head(10 * n) - model_.chain->inertialParameters()).norm(), 0.0);
  } else {
    EXPECT_EQ(robot_->numParameters(), robot_->baseParameters().rank());
  }
}

TEST_P(ChainModel, TrueParametersGiveTheChainDynamics) {
  // M, C, G, bias for parameters() equal the recursions with the chain's own inertia
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  const bool friction = std::get<2>(GetParam());
  auto data = robot_->createData();
  ChainData cd(chain);
  StateSampler sample(chain, 71);
  const Vector& pi = chain.inertialParameters();
  const Vector& theta = robot_->parameters();
  Eigen::MatrixXd M(n, n), M_ref(n, n), C(n, n), C_ref(n, n);
  Eigen::VectorXd G(n), G_ref(n), h(n), h_ref(n);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    robot_->mass(theta, q, *data, M);
    robot_->coriolis(theta, q, qd, *data, C);
    robot_->gravity(theta, q, *data, G);
    robot_->bias(theta, q, qd, *data, h);
    crba(chain, cd, pi, q, M_ref);
    coriolisMatrix(chain, cd, pi, q, qd, C_ref);
    generalizedGravity(chain, cd, pi, q, model_.gravity, G_ref);
    nonLinearEffects(chain, cd, pi, q, qd, model_.gravity, h_ref);
    if (friction) {
      for (int k = 0; k < n; ++k) {
        const double sign = qd(k) > 0.0 ? 1.0 : (qd(k) < 0.0 ? -1.0 : 0.0);
        h_ref(k) += chain.joint(k).damping * qd(k) + chain.joint(k).friction * sign;
      }
    }
    EXPECT_LT(relativeError(M, M_ref), 1e-9) << "trial " << trial;
    EXPECT_LT(relativeError(C, C_ref), 1e-9) << "trial " << trial;
    EXPECT_LT(relativeError(G, G_ref, 1.0), 1e-9) << "trial " << trial;
    EXPECT_LT(relativeError(h, h_ref), 1e-9) << "trial " << trial;
  }
}

TEST_P(ChainModel, RegressorIdentityForArbitraryParameters) {
  // Y theta = M(theta) qr_dd + C(theta) qr_d + G(theta) (+ friction) for any theta, e.g. estimates
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  const int l = robot_->numParameters();
  const bool friction = std::get<2>(GetParam());
  auto data = robot_->createData();
  StateSampler sample(chain, 72);
  std::mt19937_64 rng(72);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd Y(n, l), M(n, n), C(n, n);
  Eigen::VectorXd G(n), h(n);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd theta = robot_->parameters();
    for (int k = 0; k < l; ++k) theta(k) += 0.1 * normal(rng);
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0), qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    robot_->regressor(q, qd, qr_d, qr_dd, *data, Y);
    robot_->mass(theta, q, *data, M);
    robot_->coriolis(theta, q, qd, *data, C);
    robot_->gravity(theta, q, *data, G);
    Eigen::VectorXd expected = M * qr_dd + C * qr_d + G;
    if (friction) {
      // fv qr_d + fc sign(qd) with the friction entries of the full vector behind theta
      Eigen::VectorXd full = theta;
      if (std::get<1>(GetParam()) == Parameterisation::Base) {
        full.resize(12 * n);
        baseToFull(robot_->baseParameters(), theta, full);
      }
      for (int k = 0; k < n; ++k) {
        const double sign = qd(k) > 0.0 ? 1.0 : (qd(k) < 0.0 ? -1.0 : 0.0);
        expected(k) += full(10 * n + 2 * k) * qr_d(k) + full(10 * n + 2 * k + 1) * sign;
      }
    }
    EXPECT_LT(relativeError(Eigen::VectorXd(Y * theta), expected), 1e-10) << "trial " << trial;
    // with qr = q: tau = M qdd + bias = Y(q, qd, qd, qdd) theta, friction included
    robot_->regressor(q, qd, qd, qr_dd, *data, Y);
    robot_->bias(theta, q, qd, *data, h);
    EXPECT_LT(relativeError(Eigen::VectorXd(Y * theta), Eigen::VectorXd(M * qr_dd + h)), 1e-10);
  }
}

TEST_P(ChainModel, CoriolisKeepsSkewSymmetryForTheModelParameters) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  auto data = robot_->createData();
  StateSampler sample(chain, 73);
  const Vector& theta = robot_->parameters();
  Eigen::MatrixXd Mp(n, n), Mm(n, n), C(n, n);
  const Eigen::VectorXd q = sample.position();
  const Eigen::VectorXd qd = sample.vector(2.0);
  robot_->mass(theta, q + kFdStep * qd, *data, Mp);
  robot_->mass(theta, q - kFdStep * qd, *data, Mm);
  robot_->coriolis(theta, q, qd, *data, C);
  const Eigen::MatrixXd N = (Mp - Mm) / (2.0 * kFdStep) - 2.0 * C;
  EXPECT_LT((N + N.transpose()).norm(), kFdTolerance * (Mp.norm() * qd.norm() + C.norm()));
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return std::get<0>(info.param) +
         (std::get<1>(info.param) == Parameterisation::Full ? "_full" : "_base") +
         (std::get<2>(info.param) ? "_friction" : "");
}

INSTANTIATE_TEST_SUITE_P(Models, ChainModel,
                         ::testing::Combine(::testing::ValuesIn(modelNames()),
                                            ::testing::Values(Parameterisation::Full,
                                                              Parameterisation::Base),
                                            ::testing::Bool()),
                         caseName);

TEST(ChainModelErrors, NullChainThrows) {
  EXPECT_THROW(ChainRobotModel(nullptr, Eigen::Vector3d(0, 0, -9.81)), std::invalid_argument);
}

}  // namespace
}  // namespace apfc::rbd::test

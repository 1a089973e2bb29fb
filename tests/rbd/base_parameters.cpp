// Base inertial parameters: the base regressor reproduces the full one's torques, the rank agrees
// with an independent SVD, and the reported map is deterministic.
#include "apfc/model/rbd/base_parameters.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "apfc/model/rbd/regressor.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class BaseParams : public ::testing::TestWithParam<std::tuple<std::string, bool>> {
 protected:
  void SetUp() override {
    model_ = loadCase(std::get<0>(GetParam()));
    friction_ = std::get<1>(GetParam());
  }
  // full regressor with or without the friction columns
  void fullRegressor(ChainData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd& qr_d, const Eigen::VectorXd& qr_dd,
                     Eigen::MatrixXd& Y) const {
    const int n = model_.chain->nq();
    jointTorqueRegressor(*model_.chain, data, q, qd, qr_d, qr_dd, model_.gravity,
                         Y.leftCols(10 * n));
    if (friction_) frictionRegressor(qd, qr_d, Y.rightCols(2 * n));
  }
  ModelCase model_;
  bool friction_ = false;
};

TEST_P(BaseParams, BaseRegressorReproducesTorque) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  BaseParameterOptions options;
  options.friction = friction_;
  const BaseParameters map = computeBaseParameters(chain, model_.gravity, options);
  const int p = (friction_ ? 12 : 10) * n;
  const int r = map.rank();
  ASSERT_EQ(map.num_full, p);
  ASSERT_EQ(static_cast<int>(map.dependent.size()), p - r);
  ASSERT_EQ(static_cast<int>(map.names.size()), r);
  std::cout << "[ info ] " << model_.name << (friction_ ? " + friction" : "") << ": " << p
            << " full parameters, base rank " << r << "\n";

  // the chain's full parameters (friction: arbitrary positive values)
  Eigen::VectorXd theta(p);
  theta.head(10 * n) = chain.inertialParameters();
  if (friction_) {
    for (int k = 0; k < 2 * n; ++k) theta(10 * n + k) = 0.3 + 0.1 * k;
  }
  Eigen::VectorXd theta_base(r), theta_back(p);
  fullToBase(map, theta, theta_base);
  baseToFull(map, theta_base, theta_back);

  ChainData data(chain);
  StateSampler sample(chain, 61);  // other states than the map's samples
  Eigen::MatrixXd Y(n, p), Yb(n, r);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0), qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    fullRegressor(data, q, qd, qr_d, qr_dd, Y);
    baseRegressor(map, Y, Yb);
    const Eigen::VectorXd tau = Y * theta;
    const double err = relativeError(Eigen::VectorXd(Yb * theta_base), tau);
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-9) << "trial " << trial;
    EXPECT_LT(relativeError(Eigen::VectorXd(Y * theta_back), tau), 1e-9);
  }
  std::cout << "[ info ] max |Y_b theta_base - Y theta| / |Y theta| = " << worst << "\n";
}

TEST_P(BaseParams, RankAgreesWithSingularValuesOfFreshSamples) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  BaseParameterOptions options;
  options.friction = friction_;
  const BaseParameters map = computeBaseParameters(chain, model_.gravity, options);
  const int p = (friction_ ? 12 : 10) * n;
  ChainData data(chain);
  StateSampler sample(chain, 62);
  const int N = 60;
  Eigen::MatrixXd W(N * n, p), Y(n, p);
  for (int s = 0; s < N; ++s) {
    const Eigen::VectorXd q = sample.position();
    fullRegressor(data, q, sample.vector(2.0), sample.vector(2.0), sample.vector(5.0), Y);
    W.middleRows(s * n, n) = Y;
  }
  // unit columns, then count singular values above 1e-8 of the largest
  for (int c = 0; c < p; ++c) {
    const double norm = W.col(c).norm();
    if (norm > 1e-12) W.col(c) /= norm;
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues();
  int rank = 0;
  for (int k = 0; k < sv.size(); ++k) rank += sv(k) > 1e-8 * sv(0) ? 1 : 0;
  EXPECT_EQ(rank, map.rank());
  // a clear gap between the kept and the dropped directions
  if (rank < sv.size()) {
    std::cout << "[ info ] singular values around the rank: " << sv(rank - 1) << " | " << sv(rank)
              << "\n";
    EXPECT_GT(sv(rank - 1), 1e4 * sv(rank));
  }
}

TEST_P(BaseParams, SameSeedSameMap) {
  BaseParameterOptions options;
  options.friction = friction_;
  const BaseParameters a = computeBaseParameters(*model_.chain, model_.gravity, options);
  const BaseParameters b = computeBaseParameters(*model_.chain, model_.gravity, options);
  EXPECT_EQ(a.independent, b.independent);
  EXPECT_EQ((a.beta - b.beta).norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Models, BaseParams,
                         ::testing::Combine(::testing::ValuesIn(modelNames()), ::testing::Bool()));

TEST(BaseParamsIiwa, FirstLinkKeepsOnlyItsAxialInertia) {
  // joint 1 of the iiwa turns about the vertical: of link 1 only Izz1 (regrouped) is identifiable
  const ModelCase iiwa = loadCase("iiwa14");
  const BaseParameters map = computeBaseParameters(*iiwa.chain, iiwa.gravity);
  int link1 = 0;
  for (int index : map.independent) link1 += index < 10 ? 1 : 0;
  EXPECT_EQ(link1, 1);
  EXPECT_EQ(map.independent.front(), 9);  // Izz1
  EXPECT_EQ(map.names.front(), "Izz1R");
  EXPECT_EQ(map.rank(), 43);  // 1 + 6 x 7 for a 7R arm whose first axis is vertical
  std::cout << "[ info ] iiwa14 base parameters (" << map.rank() << "):";
  for (const std::string& name : map.names) std::cout << " " << name;
  std::cout << "\n";
}

TEST(BaseParamsOptions, RejectsBadTolerance) {
  const ModelCase planar = loadCase("planar3");
  BaseParameterOptions options;
  options.tolerance = 0.0;
  EXPECT_THROW(computeBaseParameters(*planar.chain, planar.gravity, options),
               std::invalid_argument);
}

}  // namespace
}  // namespace apfc::rbd::test

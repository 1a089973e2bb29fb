// The Slotine-Li products without the regressor (slotine_li_products.hpp): Y pi and Y^T s equal
// the regressor's (jointTorqueRegressor, then the products) to 1e-12 relative at random states,
// random parameters and random s, on every model and the seeded random arms; with qr_d = qd,
// qr_dd = qdd, Y pi is RNEA's torque; ChainRobotModel::regressorProducts equals the regressor
// route (RobotModel's default) in the full and base parameterisations, with and without friction.
#include "apfc/model/rbd/slotine_li_products.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <random>

#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "apfc/model/rbd/regressor.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

// max |a - b| relative to the largest entry of |Y| |x| (the scale of the sums' terms: they cancel
// where gravity balances the motion, and entries structurally zero in Y may round to tiny values)
double productError(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::MatrixXd& Y,
                    const Eigen::VectorXd& x, bool transposed) {
  const double scale = transposed ? (Y.cwiseAbs().transpose() * x.cwiseAbs()).maxCoeff()
                                  : (Y.cwiseAbs() * x.cwiseAbs()).maxCoeff();
  return (a - b).cwiseAbs().maxCoeff() / std::max(scale, 1e-300);
}

// the worst relative differences of the products from the regressor's, over trials random states
void checkProducts(const Chain& chain, const Eigen::Vector3d& gravity, std::uint64_t seed,
                   int trials, const std::string& what) {
  const int n = chain.nq();
  ChainData data(chain), data_ref(chain);
  StateSampler sample(chain, seed);
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd Y(n, 10 * n);
  Eigen::VectorXd pi(10 * n), Ypi(n), Yts(10 * n), tau(n);
  double worst_pi = 0.0, worst_ts = 0.0, worst_rnea = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    for (int k = 0; k < 10 * n; ++k) pi(k) = normal(rng);
    // a physical parameter vector every other trial (the estimates of a run are near one)
    if (trial % 2 == 1) pi = chain.inertialParameters();
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    const Eigen::VectorXd s = sample.vector(1.0);
    jointTorqueRegressor(chain, data_ref, q, qd, qr_d, qr_dd, gravity, Y);
    Ypi.setConstant(std::numeric_limits<double>::quiet_NaN());
    Yts.setConstant(std::numeric_limits<double>::quiet_NaN());
    slotineLiProducts(chain, data, pi, q, qd, qr_d, qr_dd, s, gravity, Ypi, Yts);
    ASSERT_TRUE(Ypi.allFinite() && Yts.allFinite()) << what << " trial " << trial;
    const double e_pi = productError(Ypi, Y * pi, Y, pi, false);
    const double e_ts = productError(Yts, Y.transpose() * s, Y, s, true);
    EXPECT_LT(e_pi, 1e-12) << what << " trial " << trial;
    EXPECT_LT(e_ts, 1e-12) << what << " trial " << trial;
    // two velocities equal: qr_d = qd, qr_dd = qdd gives the RNEA torque
    slotineLiProducts(chain, data, pi, q, qd, qd, qr_dd, s, gravity, Ypi, Yts);
    rnea(chain, data_ref, pi, q, qd, qr_dd, gravity, tau);
    const double e_rnea = relativeError(Ypi, tau);
    EXPECT_LT(e_rnea, 1e-11) << what << " trial " << trial;
    worst_pi = std::max(worst_pi, e_pi);
    worst_ts = std::max(worst_ts, e_ts);
    worst_rnea = std::max(worst_rnea, e_rnea);
  }
  std::cout << "[ info ] " << what << ": max rel. diff. Y pi " << worst_pi << ", Y^T s " << worst_ts
            << ", qr = qd against rnea " << worst_rnea << "\n";
}

class SlotineLiProducts : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(SlotineLiProducts, EqualTheRegressorsProductsToRounding) {
  checkProducts(*model_.chain, model_.gravity, 161, 100, GetParam());
}

TEST(SlotineLiProductsRandomArms, EqualTheRegressorsProductsToRounding) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    checkProducts(randomArm(seed).chain, Eigen::Vector3d(0.0, 0.0, -9.81), 170 + seed, 30,
                  "random arm " + std::to_string(seed));
  }
}

TEST(SlotineLiProductsSupport, AJointsEntriesOfYtsVanishBeforeItsAxisCarriesS) {
  // Y's (k, i) block is zero for k > i: with s = e_k, Y^T s has no entries on the bodies before k
  const ModelCase mc = loadCase("iiwa14");
  const Chain& chain = *mc.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 5);
  Eigen::VectorXd Ypi(n), Yts(10 * n);
  const Eigen::VectorXd pi = chain.inertialParameters();
  const Eigen::VectorXd q = sample.position(), qd = sample.vector(2.0);
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd s = Eigen::VectorXd::Unit(n, k);
    slotineLiProducts(chain, data, pi, q, qd, qd, qd, s, mc.gravity, Ypi, Yts);
    EXPECT_TRUE((Yts.head(10 * k).array() == 0.0).all()) << "joint " << k;
    EXPECT_GT(Yts.segment(10 * k, 10).cwiseAbs().maxCoeff(), 0.0) << "joint " << k;
  }
}

TEST_P(SlotineLiProducts, ChainRobotModelEqualsTheRegressorRouteInEveryParameterisation) {
  const int n = model_.chain->nq();
  for (const auto parameterisation : {Parameterisation::Full, Parameterisation::Base}) {
    for (const bool friction : {false, true}) {
      ChainRobotModelOptions options;
      options.parameterisation = parameterisation;
      options.friction = friction;
      const ChainRobotModel robot(model_.chain, model_.gravity, options);
      const std::string which = GetParam() + " " +
                                (parameterisation == Parameterisation::Full ? "full" : "base") +
                                (friction ? "+friction" : "");
      const int l = robot.numParameters();
      auto rd = robot.createData();
      auto rd_ref = robot.createData();
      StateSampler sample(*model_.chain, 181);
      std::mt19937_64 rng(182);
      std::normal_distribution<double> normal;
      Eigen::MatrixXd Y(n, l), Y_ref(n, l);
      Eigen::VectorXd Yth(n), Yts(l), Yth_ref(n), Yts_ref(l);
      double worst = 0.0;
      for (int trial = 0; trial < 40; ++trial) {
        Eigen::VectorXd theta = robot.parameters();
        if (trial % 2 == 0)
          for (int k = 0; k < l; ++k) theta(k) *= 1.0 + 0.5 * normal(rng);
        const Eigen::VectorXd q = sample.position();
        Eigen::VectorXd qd = sample.vector(2.0);
        const Eigen::VectorXd qr_d = sample.vector(2.0), qr_dd = sample.vector(5.0);
        const Eigen::VectorXd s = sample.vector(1.0);
        if (trial == 3) qd(0) = 0.0;  // sign(0) = 0 in the Coulomb column
        robot.regressorProducts(q, qd, qr_d, qr_dd, theta, s, *rd, Y, Yth, Yts);
        robot.RobotModel::regressorProducts(q, qd, qr_d, qr_dd, theta, s, *rd_ref, Y_ref, Yth_ref,
                                            Yts_ref);
        const double e = std::max(productError(Yth, Yth_ref, Y_ref, theta, false),
                                  productError(Yts, Yts_ref, Y_ref, s, true));
        EXPECT_LT(e, 1e-12) << which << " trial " << trial;
        worst = std::max(worst, e);
      }
      std::cout << "[ info ] " << which << ": max rel. diff. from the regressor route " << worst
                << "\n";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, SlotineLiProducts, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test

// Slotine-Li regressor of every model: Y pi = M qr_dd + C(q, qd) qr_d + G to 1e-10 relative, with
// the C of coriolisMatrix, and the friction columns; the same identity for random parameter
// vectors theta on the models, the seeded random arms (random_chain.hpp) and random chains of
// mixed joints up to n = 40 (more rows than the kernel's row block of 32).
#include "apfc/model/rbd/regressor.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class Regressor : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(Regressor, RegressorTimesParametersIsSlotineLiTorque) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 51);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd Y(n, 10 * n), M(n, n), C(n, n);
  Eigen::VectorXd G(n), tau_sl(n);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    jointTorqueRegressor(chain, data, q, qd, qr_d, qr_dd, model_.gravity, Y);
    crba(chain, data, pi, q, M);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    const Eigen::VectorXd expected = M * qr_dd + C * qr_d + G;
    const Eigen::VectorXd Ypi = Y * pi;
    const double err = relativeError(Ypi, expected);
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-10) << "trial " << trial;
    // the recursion behind it, and C qr_d alone (no acceleration, no gravity)
    slotineLiRnea(chain, data, pi, q, qd, qr_d, qr_dd, model_.gravity, tau_sl);
    EXPECT_LT(relativeError(Ypi, tau_sl), 1e-10);
  }
  std::cout << "[ info ] " << GetParam()
            << ": max |Y pi - (M qr_dd + C qr_d + G)| / |.| = " << worst << "\n";
}

TEST_P(Regressor, RecursiveRegressorEqualsBlockwiseToRounding) {
  // the one-pass recursion against the previous blockwise route, entry by entry, relative to |Y|
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain), data_ref(chain);
  StateSampler sample(chain, 55);
  Eigen::MatrixXd Y(n, 10 * n), Y_ref(n, 10 * n);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    Y.setConstant(std::numeric_limits<double>::quiet_NaN());
    jointTorqueRegressor(chain, data, q, qd, qr_d, qr_dd, model_.gravity, Y);
    jointTorqueRegressorBlockwise(chain, data_ref, q, qd, qr_d, qr_dd, model_.gravity, Y_ref);
    ASSERT_TRUE(Y.allFinite()) << "trial " << trial;
    // a few hundred roundings per entry at most (O(n) products of unit-size factors)
    EXPECT_LE((Y - Y_ref).cwiseAbs().maxCoeff(), 100.0 * n * eps * Y_ref.cwiseAbs().maxCoeff())
        << "trial " << trial;
    // the regressor identity with the measured velocity: Y(q, qd, qd, qdd) pi = RNEA's tau
    Eigen::VectorXd tau(n);
    jointTorqueRegressor(chain, data, q, qd, qd, qr_dd, model_.gravity, Y);
    rnea(chain, data_ref, chain.inertialParameters(), q, qd, qr_dd, model_.gravity, tau);
    EXPECT_LT(relativeError(Eigen::VectorXd(Y * chain.inertialParameters()), tau), 1e-12);
  }
}

TEST_P(Regressor, CoriolisPartOfRegressorIsCoriolisMatrixTimesReferenceVelocity) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 52);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd Y(n, 10 * n), C(n, n);
  const Eigen::Vector3d no_gravity = Eigen::Vector3d::Zero();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qr_d = sample.vector(2.0);
    jointTorqueRegressor(chain, data, q, qd, qr_d, Eigen::VectorXd::Zero(n), no_gravity, Y);
    coriolisMatrix(chain, data, pi, q, qd, C);
    EXPECT_LT(relativeError(Eigen::VectorXd(Y * pi), Eigen::VectorXd(C * qr_d)), 1e-10);
  }
}

TEST_P(Regressor, BodyForceRegressorIsNewtonEulerForce) {
  // A(a, v, w) pi = I a + (v x* (I w) + w x* (I v)) / 2 for an arbitrary inertia and motions
  std::mt19937_64 rng(53);
  std::normal_distribution<double> normal;
  auto vec = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 10, 1> pi;
    for (int k = 0; k < 10; ++k) pi(k) = normal(rng);
    const Motion a{vec(), vec()}, v{vec(), vec()}, w{vec(), vec()};
    const Inertia I = inertiaFromParameters(pi);
    const Force f = I * a + (crossStar(v, I * w) + crossStar(w, I * v)) * 0.5;
    Vector6 f6;
    f6 << f.n, f.f;
    const Vector6 Api = bodyForceRegressor(a, v, w) * pi;
    EXPECT_LT(relativeError(Api, f6), 1e-14);
  }
}

TEST_P(Regressor, FrictionColumnsGiveViscousAndCoulombTorque) {
  const int n = model_.chain->nq();
  StateSampler sample(*model_.chain, 54);
  Eigen::VectorXd qd = sample.vector(2.0);
  qd(0) = 0.0;  // sign(0) = 0
  const Eigen::VectorXd qr_d = sample.vector(2.0);
  Eigen::MatrixXd Yf(n, 2 * n);
  frictionRegressor(qd, qr_d, Yf);
  Eigen::VectorXd phi(2 * n);
  for (int k = 0; k < n; ++k) {
    phi(2 * k) = 0.5 + k;
    phi(2 * k + 1) = 0.1 * (k + 1);
  }
  const Eigen::VectorXd tau = Yf * phi;
  for (int k = 0; k < n; ++k) {
    const double sign = qd(k) > 0.0 ? 1.0 : (qd(k) < 0.0 ? -1.0 : 0.0);
    EXPECT_DOUBLE_EQ(tau(k), phi(2 * k) * qr_d(k) + phi(2 * k + 1) * sign);
  }
}

TEST(RegressorNames, OrderAndCount) {
  const auto names = regressorParameterNames(2, true);
  ASSERT_EQ(names.size(), 24u);
  EXPECT_EQ(names[0], "m1");
  EXPECT_EQ(names[1], "mcx1");
  EXPECT_EQ(names[9], "Izz1");
  EXPECT_EQ(names[10], "m2");
  EXPECT_EQ(names[20], "fv1");
  EXPECT_EQ(names[23], "fc2");
}

// A chain of n joints with random placements, revolute or prismatic (one in three), about
// coordinate axes or arbitrary unit axes, and random inertias.
Chain randomMixedChain(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto vec = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  std::vector<Joint> joints(static_cast<std::size_t>(n));
  std::vector<Body> bodies(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Joint& j = joints[static_cast<std::size_t>(i)];
    j.name = "j" + std::to_string(i);
    j.type = unit(rng) < 1.0 / 3.0 ? JointType::Prismatic : JointType::Revolute;
    const Eigen::Vector4d quat(normal(rng), normal(rng), normal(rng), normal(rng));
    j.placement.R = Eigen::Quaterniond(quat.normalized()).toRotationMatrix();
    j.placement.p = 0.3 * vec();
    j.axis = unit(rng) < 0.5 ? Eigen::Vector3d::Unit(static_cast<int>(3.0 * unit(rng)) % 3)
                             : vec().normalized();
    Body& b = bodies[static_cast<std::size_t>(i)];
    b.name = "b" + std::to_string(i);
    b.mass = 0.1 + unit(rng);
    b.com = 0.1 * vec();
    b.inertia = (0.01 + 0.1 * vec().cwiseAbs().array()).matrix().asDiagonal();
  }
  return Chain(joints, bodies);
}

// The same joints with other bodies: the regressor must not change.
Chain withOtherBodies(const Chain& chain, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Body> bodies = chain.bodies();
  for (Body& b : bodies) {
    b.mass = 0.5 + 3.0 * unit(rng);
    b.com = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.2;
    b.inertia = Eigen::Vector3d(0.1 + unit(rng), 0.1 + unit(rng), 0.1 + unit(rng)).asDiagonal();
  }
  return Chain(chain.joints(), bodies, chain.tipOffset());
}

// Y theta against the RNEA-form torques for random theta (any real 10 n-vector: no physical
// consistency is needed), random states: M qr_dd + C(q, qd) qr_d + G through crba,
// coriolisMatrix and generalizedGravity, slotineLiRnea, and with qr_d = qd the plain RNEA; Y
// against the blockwise route entry by entry; Y unchanged when the bodies change.
void checkRegressorIdentities(const Chain& chain, const Eigen::Vector3d& gravity,
                              std::uint64_t seed, int trials) {
  const int n = chain.nq();
  const Chain other = withOtherBodies(chain, seed + 1);
  ChainData data(chain), data_ref(chain), data_other(other);
  StateSampler sample(chain, seed);
  std::mt19937_64 rng(seed + 2);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd Y(n, 10 * n), Y_ref(n, 10 * n), Y_other(n, 10 * n), M(n, n), C(n, n);
  Eigen::VectorXd G(n), tau(n), theta(10 * n);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int trial = 0; trial < trials; ++trial) {
    for (int k = 0; k < 10 * n; ++k) theta(k) = normal(rng);
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    Y.setConstant(std::numeric_limits<double>::quiet_NaN());
    jointTorqueRegressor(chain, data, q, qd, qr_d, qr_dd, gravity, Y);
    ASSERT_TRUE(Y.allFinite()) << "n " << n << " trial " << trial;
    const Eigen::VectorXd Ytheta = Y * theta;
    crba(chain, data_ref, theta, q, M);
    coriolisMatrix(chain, data_ref, theta, q, qd, C);
    generalizedGravity(chain, data_ref, theta, q, gravity, G);
    EXPECT_LT(relativeError(Ytheta, Eigen::VectorXd(M * qr_dd + C * qr_d + G)), 1e-10)
        << "n " << n << " trial " << trial;
    slotineLiRnea(chain, data_ref, theta, q, qd, qr_d, qr_dd, gravity, tau);
    EXPECT_LT(relativeError(Ytheta, tau), 1e-10) << "n " << n << " trial " << trial;
    jointTorqueRegressorBlockwise(chain, data_ref, q, qd, qr_d, qr_dd, gravity, Y_ref);
    EXPECT_LE((Y - Y_ref).cwiseAbs().maxCoeff(), 100.0 * n * eps * Y_ref.cwiseAbs().maxCoeff())
        << "n " << n << " trial " << trial;
    // Y depends on the kinematics and the motion only, not on the inertial parameters
    jointTorqueRegressor(other, data_other, q, qd, qr_d, qr_dd, gravity, Y_other);
    EXPECT_TRUE(Y_other == Y) << "n " << n << " trial " << trial;
    // the two-velocity property: with qr_d = qd the Slotine-Li torque is the RNEA torque
    jointTorqueRegressor(chain, data, q, qd, qd, qr_dd, gravity, Y);
    rnea(chain, data_ref, theta, q, qd, qr_dd, gravity, tau);
    EXPECT_LT(relativeError(Eigen::VectorXd(Y * theta), tau), 1e-10)
        << "n " << n << " trial " << trial;
  }
}

TEST_P(Regressor, RandomParametersGiveTheirSlotineLiTorque) {
  checkRegressorIdentities(*model_.chain, model_.gravity, 61, 50);
}

TEST(RegressorRandomChains, RandomArmsGiveTheSlotineLiTorqueOfRandomParameters) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("random arm " + std::to_string(seed));
    checkRegressorIdentities(randomArm(seed).chain, Eigen::Vector3d(0.0, 0.0, -9.81), 70 + seed,
                             20);
  }
}

TEST(RegressorRandomChains, MixedChainsUpToFortyJoints) {
  // n = 32 fills the kernel's row block, 33 and 40 take a second block
  for (int n : {1, 2, 5, 12, 32, 33, 40}) {
    SCOPED_TRACE("mixed chain n = " + std::to_string(n));
    checkRegressorIdentities(randomMixedChain(n, 80 + static_cast<std::uint64_t>(n)),
                             Eigen::Vector3d(0.3, -0.2, -9.81), 90, n > 12 ? 4 : 20);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Regressor, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test

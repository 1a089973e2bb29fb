// Inverse dynamics of every model: the RNEA variants agree with each other and with M, C, G.
#include "apfc/model/rbd/rnea.hpp"

#include <gtest/gtest.h>

#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class Rnea : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(Rnea, InverseDynamicsEqualsMassCoriolisGravity) {
  // tau = M qdd + C qd + G with M from the CRBA, C from coriolisMatrix, G from RNEA at rest
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 31);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd M(n, n), C(n, n);
  Eigen::VectorXd G(n), tau(n);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qdd = sample.vector(5.0);
    rnea(chain, data, pi, q, qd, qdd, model_.gravity, tau);
    crba(chain, data, pi, q, M);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    const Eigen::VectorXd expected = M * qdd + C * qd + G;
    EXPECT_LT(relativeError(tau, expected), 1e-12) << "trial " << trial;
  }
}

TEST_P(Rnea, BiasIsCoriolisTimesVelocityPlusGravity) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 32);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd C(n, n);
  Eigen::VectorXd G(n), h(n), tau(n);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    nonLinearEffects(chain, data, pi, q, qd, model_.gravity, h);
    rnea(chain, data, pi, q, qd, Eigen::VectorXd::Zero(n), model_.gravity, tau);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    EXPECT_LT(relativeError(h, tau), 1e-15) << "trial " << trial;
    EXPECT_LT(relativeError(Eigen::VectorXd(C * qd + G), h), 1e-12) << "trial " << trial;
  }
}

TEST_P(Rnea, SlotineLiFormReducesToRneaAndSplitsLinearly) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 33);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd M(n, n), C(n, n);
  Eigen::VectorXd G(n), tau(n), tau_sl(n);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    const Eigen::VectorXd qr_d = sample.vector(2.0);
    const Eigen::VectorXd qr_dd = sample.vector(5.0);
    // qr = qd: the plain inverse dynamics
    rnea(chain, data, pi, q, qd, qr_dd, model_.gravity, tau);
    slotineLiRnea(chain, data, pi, q, qd, qd, qr_dd, model_.gravity, tau_sl);
    EXPECT_LT(relativeError(tau_sl, tau), 1e-14);
    // qr != qd: M qr_dd + C(q, qd) qr_d + G with the same C as coriolisMatrix
    slotineLiRnea(chain, data, pi, q, qd, qr_d, qr_dd, model_.gravity, tau_sl);
    crba(chain, data, pi, q, M);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    const Eigen::VectorXd expected = M * qr_dd + C * qr_d + G;
    EXPECT_LT(relativeError(tau_sl, expected), 1e-12) << "trial " << trial;
  }
}

TEST_P(Rnea, GravityTorqueIsThePotentialGradient) {
  // G = dU/dq with U(q) = -sum_i m_i g . c_i(q) (world centres of mass), by central differences
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 34);
  auto potential = [&](const Eigen::VectorXd& q) {
    forwardKinematics(chain, data, q);
    double U = 0.0;
    for (int i = 0; i < n; ++i) {
      const Pose& oX = data.oX[static_cast<std::size_t>(i)];
      const Body& b = chain.body(i);
      U -= b.mass * model_.gravity.dot(oX.R * b.com + oX.p);
    }
    return U;
  };
  Eigen::VectorXd G(n), G_fd(n);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = sample.position();
    generalizedGravity(chain, data, chain.inertialParameters(), q, model_.gravity, G);
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd e = kFdStep * Eigen::VectorXd::Unit(n, j);
      G_fd(j) = (potential(q + e) - potential(q - e)) / (2.0 * kFdStep);
    }
    EXPECT_LT(relativeError(G, G_fd), kFdTolerance) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Rnea, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test

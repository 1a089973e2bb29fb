// Tip kinematics of every model against finite differences of forward kinematics.
#include "apfc/model/rbd/kinematics.hpp"

#include <gtest/gtest.h>

#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class Kinematics : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

// vee of the skew part of A (for A = 1 + [w]x + O(|w|^2), returns w)
Eigen::Vector3d veeSkew(const Eigen::Matrix3d& A) {
  const Eigen::Matrix3d S = 0.5 * (A - A.transpose());
  return {S(2, 1), S(0, 2), S(1, 0)};
}

TEST_P(Kinematics, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 11);
  Eigen::MatrixXd J(6, n), J_fd(6, n);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    tipJacobian(chain, data, q, J);
    const double h = kFdStep;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Pose Xp = forwardKinematics(chain, data, qp);
      const Pose Xm = forwardKinematics(chain, data, qm);
      J_fd.col(j).head<3>() = (Xp.p - Xm.p) / (2.0 * h);
      J_fd.col(j).tail<3>() = veeSkew(Xp.R * Xm.R.transpose()) / (2.0 * h);
    }
    EXPECT_LT(relativeError(J, J_fd), kFdTolerance) << "trial " << trial;
  }
}

TEST_P(Kinematics, JdotQdMatchesFiniteDifferencesOfJacobianAlongTheMotion) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 12);
  Eigen::MatrixXd Jp(6, n), Jm(6, n);
  Eigen::Matrix<double, 6, 1> jdqd;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    tipJdotQd(chain, data, q, qd, jdqd);
    // d/dt (J qd) along q(t) = q + t qd at fixed qd (qdd = 0)
    const double h = kFdStep;
    tipJacobian(chain, data, q + h * qd, Jp);
    tipJacobian(chain, data, q - h * qd, Jm);
    const Eigen::Matrix<double, 6, 1> fd = (Jp - Jm) * qd / (2.0 * h);
    EXPECT_LT(relativeError(jdqd, fd, qd.squaredNorm()), kFdTolerance) << "trial " << trial;
  }
}

TEST_P(Kinematics, TipPoseComposesBodyPosesAndTipOffset) {
  const Chain& chain = *model_.chain;
  ChainData data(chain);
  StateSampler sample(chain, 13);
  const Eigen::VectorXd q = sample.position();
  const Pose& tip = forwardKinematics(chain, data, q);
  const Pose& last = data.oX.back();
  EXPECT_LT((tip.p - (last.R * chain.tipOffset().p + last.p)).norm(), 1e-14);
  EXPECT_LT((tip.R.transpose() * tip.R - Eigen::Matrix3d::Identity()).norm(), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Models, Kinematics, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test

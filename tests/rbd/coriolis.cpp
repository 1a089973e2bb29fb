// Coriolis matrix of every model: Mdot - 2C skew-symmetric (paper Property 2, eq. 21), C qd + G the
// RNEA bias, and C linear in qd.
#include "apfc/model/rbd/coriolis.hpp"

#include <gtest/gtest.h>

#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class Coriolis : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(Coriolis, MdotMinusTwoCIsSkewSymmetric) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 41);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd Mp(n, n), Mm(n, n), C(n, n);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    // Mdot along the motion by central differences, error O(h^2) + O(eps |M| / h)
    const double h = kFdStep;
    crba(chain, data, pi, q + h * qd, Mp);
    crba(chain, data, pi, q - h * qd, Mm);
    const Eigen::MatrixXd Mdot = (Mp - Mm) / (2.0 * h);
    coriolisMatrix(chain, data, pi, q, qd, C);
    const Eigen::MatrixXd N = Mdot - 2.0 * C;
    const double scale = Mdot.norm() + C.norm() + Mp.norm() * qd.norm();
    EXPECT_LT((N + N.transpose()).norm(), kFdTolerance * scale) << "trial " << trial;
    // and xi^T (Mdot / 2 - C) xi = 0 for an arbitrary xi (eq. 21)
    const Eigen::VectorXd xi = sample.vector(1.0);
    EXPECT_LT(std::abs(xi.dot(N * xi)), kFdTolerance * scale * xi.squaredNorm());
  }
}

TEST_P(Coriolis, CoriolisTimesVelocityPlusGravityIsRneaAtZeroAcceleration) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 42);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd C(n, n);
  Eigen::VectorXd G(n), tau(n);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    rnea(chain, data, pi, q, qd, Eigen::VectorXd::Zero(n), model_.gravity, tau);
    EXPECT_LT(relativeError(Eigen::VectorXd(C * qd + G), tau), 1e-12) << "trial " << trial;
  }
}

TEST_P(Coriolis, CoriolisIsLinearInVelocity) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 43);
  const Vector& pi = chain.inertialParameters();
  const Eigen::VectorXd q = sample.position();
  const Eigen::VectorXd a = sample.vector(2.0);
  const Eigen::VectorXd b = sample.vector(2.0);
  Eigen::MatrixXd Ca(n, n), Cb(n, n), Cab(n, n), C0(n, n);
  coriolisMatrix(chain, data, pi, q, a, Ca);
  coriolisMatrix(chain, data, pi, q, b, Cb);
  coriolisMatrix(chain, data, pi, q, 0.5 * a - 2.0 * b, Cab);
  coriolisMatrix(chain, data, pi, q, Eigen::VectorXd::Zero(n), C0);
  EXPECT_LT(relativeError(Cab, 0.5 * Ca - 2.0 * Cb), 1e-13);
  EXPECT_EQ(C0.norm(), 0.0);
}

TEST_P(Coriolis, CoriolisIsTheChristoffelSymbolMatrix) {
  // C_ij = sum_k (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k / 2, dM/dq_k by central differences
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 44);
  const Vector& pi = chain.inertialParameters();
  std::vector<Eigen::MatrixXd> dM(static_cast<std::size_t>(n), Eigen::MatrixXd(n, n));
  Eigen::MatrixXd Mp(n, n), Mm(n, n), C(n, n), C_fd(n, n);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd e = kFdStep * Eigen::VectorXd::Unit(n, k);
      crba(chain, data, pi, q + e, Mp);
      crba(chain, data, pi, q - e, Mm);
      dM[static_cast<std::size_t>(k)] = (Mp - Mm) / (2.0 * kFdStep);
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double c = 0.0;
        for (int k = 0; k < n; ++k) {
          const auto uk = static_cast<std::size_t>(k);
          c += 0.5 *
               (dM[uk](i, j) + dM[static_cast<std::size_t>(j)](i, k) -
                dM[static_cast<std::size_t>(i)](j, k)) *
               qd(k);
        }
        C_fd(i, j) = c;
      }
    }
    coriolisMatrix(chain, data, pi, q, qd, C);
    EXPECT_LT((C - C_fd).norm(), kFdTolerance * (C.norm() + Mp.norm() * qd.norm()))
        << "trial " << trial;
  }
}

TEST_P(Coriolis, CoriolisIsSymmetricInItsTwoVelocities) {
  // C(q, x) y = C(q, y) x, the property that singles out the Christoffel form
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 45);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd Cx(n, n), Cy(n, n);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd x = sample.vector(2.0), y = sample.vector(2.0);
    coriolisMatrix(chain, data, pi, q, x, Cx);
    coriolisMatrix(chain, data, pi, q, y, Cy);
    EXPECT_LT(relativeError(Eigen::VectorXd(Cx * y), Eigen::VectorXd(Cy * x)), 1e-13);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Coriolis, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test

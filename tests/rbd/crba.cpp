// Joint-space inertia matrix of every model: symmetric positive definite and equal to the RNEA
// columns M e_j = rnea(q, 0, e_j) - G.
#include "apfc/model/rbd/crba.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class Crba : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(Crba, InertiaMatrixIsSymmetricPositiveDefinite) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 21);
  Eigen::MatrixXd M(n, n);
  for (int trial = 0; trial < 50; ++trial) {
    crba(chain, data, chain.inertialParameters(), sample.position(), M);
    EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm());
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues()(0);
    EXPECT_GT(lambda_min, 0.0) << "trial " << trial;
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success);
  }
}

TEST_P(Crba, InertiaMatrixEqualsRneaColumns) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 22);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd M(n, n), M_rnea(n, n);
  Eigen::VectorXd G(n), tau(n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = sample.position();
    crba(chain, data, pi, q, M);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    for (int j = 0; j < n; ++j) {
      rnea(chain, data, pi, q, zero, Eigen::VectorXd::Unit(n, j), model_.gravity, tau);
      M_rnea.col(j) = tau - G;
    }
    EXPECT_LT(relativeError(M, M_rnea), 1e-13) << "trial " << trial;
  }
}

TEST_P(Crba, InertiaMatrixIsLinearInTheParameters) {
  // M(a pi1 + b pi2) = a M(pi1) + b M(pi2) for arbitrary (inconsistent) parameter vectors
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 23);
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal;
  Eigen::VectorXd pi1(10 * n), pi2(10 * n);
  for (int k = 0; k < 10 * n; ++k) {
    pi1(k) = normal(rng);
    pi2(k) = normal(rng);
  }
  const Eigen::VectorXd q = sample.position();
  Eigen::MatrixXd M1(n, n), M2(n, n), M12(n, n);
  crba(chain, data, pi1, q, M1);
  crba(chain, data, pi2, q, M2);
  crba(chain, data, 2.0 * pi1 - 3.0 * pi2, q, M12);
  EXPECT_LT(relativeError(M12, 2.0 * M1 - 3.0 * M2), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Models, Crba, ::testing::ValuesIn(modelNames()));

}  // namespace
}  // namespace apfc::rbd::test

// Momentum and bias regressors of every model: Phi pi = M qd and Xi pi = G - C^T qd against the
// CRBA, coriolisMatrix and RNEA at rest; through ChainRobotModel (full and base parameters, with and
// without friction) equal to the generic route of regressor() differences to rounding.
#include "apfc/model/rbd/momentum_regressor.hpp"

#include <gtest/gtest.h>

#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

class MomentumRegressor : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadCase(GetParam()); }
  ModelCase model_;
};

TEST_P(MomentumRegressor, GivesMomentumAndGravityMinusCoriolisTransposeQd) {
  const Chain& chain = *model_.chain;
  const int n = chain.nq();
  ChainData data(chain);
  StateSampler sample(chain, 61);
  const Vector& pi = chain.inertialParameters();
  Eigen::MatrixXd Phi(n, 10 * n), Xi(n, 10 * n), M(n, n), C(n, n);
  Eigen::VectorXd G(n);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = sample.position();
    const Eigen::VectorXd qd = sample.vector(2.0);
    // rubbish in the outputs: every entry must be written
    Phi.setConstant(1e300);
    Xi.setConstant(-1e300);
    momentumRegressors(chain, data, q, qd, model_.gravity, Phi, Xi);
    crba(chain, data, pi, q, M);
    coriolisMatrix(chain, data, pi, q, qd, C);
    generalizedGravity(chain, data, pi, q, model_.gravity, G);
    const Eigen::VectorXd p = M * qd;
    const Eigen::VectorXd bias = G - C.transpose() * qd;
    EXPECT_LT(relativeError(Phi * pi, p), 1e-10) << "trial " << trial;
    // relative to the larger of the two terms: G - C^T qd may nearly cancel
    const double scale = std::max(G.norm(), (C.transpose() * qd).norm());
    EXPECT_LT((Xi * pi - bias).norm(), 1e-10 * std::max(scale, 1e-12)) << "trial " << trial;
    // blocks below the diagonal: joint k does not see the bodies before it
    for (int k = 1; k < n; ++k) {
      EXPECT_EQ(Phi.row(k).head(10 * k).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(Xi.row(k).head(10 * k).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, MomentumRegressor, ::testing::ValuesIn(modelNames()));

using Case = std::tuple<std::string, Parameterisation, bool>;

class ModelMomentumRegressor : public ::testing::TestWithParam<Case> {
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

TEST_P(ModelMomentumRegressor, EqualsRegressorDifferencesToRounding) {
  const int n = robot_->nq();
  const int l = robot_->numParameters();
  auto data = robot_->createData();
  StateSampler sample(*model_.chain, 62);
  Eigen::MatrixXd Phi(n, l), Xi(n, l), Yg(n, l), Phi_ref(n, l), Xi_ref(n, l), Ye(n, l);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = sample.position();
    Eigen::VectorXd qd = sample.vector(2.0);
    if (trial % 10 == 0) qd(trial % n) = 0.0;  // sign(0) = 0 of the Coulomb column
    robot_->momentumRegressors(q, qd, *data, Phi, Xi);
    // the generic route of control/adaptation.cpp
    robot_->regressor(q, qd, zero, zero, *data, Yg);
    robot_->regressor(q, qd, zero, qd, *data, Phi_ref);
    Phi_ref -= Yg;
    Xi_ref = Yg;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd e = zero;
      e(k) = 1.0;
      robot_->regressor(q, qd, e, zero, *data, Ye);
      Ye -= Yg;
      Xi_ref.row(k) -= qd.transpose() * Ye;
    }
    // friction is not part of C: the probes read its viscous column as C e_k, and the bias needs
    // +tau_f(qd) instead (checked against the dynamics below)
    if (std::get<2>(GetParam()) && std::get<1>(GetParam()) == Parameterisation::Full)
      for (int k = 0; k < n; ++k) Xi_ref(k, 10 * n + 2 * k) = qd(k);
    // rounding of the differences: a few eps of the regressors' size
    const double tol = 1e-12 * (1.0 + Yg.norm() + Phi_ref.norm());
    EXPECT_LT((Phi - Phi_ref).norm(), tol) << "trial " << trial;
    // (with friction in base parameters the columns' places are the map's: the balance below)
    if (!std::get<2>(GetParam()) || std::get<1>(GetParam()) == Parameterisation::Full) {
      EXPECT_LT((Xi - Xi_ref).norm(), tol) << "trial " << trial;
    }
    // and p = M qd in this parameterisation (friction has no momentum)
    const Eigen::VectorXd& theta = robot_->parameters();
    Eigen::MatrixXd M(n, n);
    robot_->mass(theta, q, *data, M);
    const Eigen::VectorXd expected = M * qd;
    EXPECT_LT(relativeError(Phi * theta, expected), 1e-10);
    // the momentum balance: Xi theta = G - C^T qd + tau_f(qd), and h = C qd + G + tau_f(qd), so
    // Xi theta - h = -(C + C^T) qd = -Mdot qd, with Mdot from central differences along qd
    const double s = 1e-6;
    Eigen::MatrixXd Mp(n, n), Mm(n, n);
    robot_->mass(theta, q + s * qd, *data, Mp);
    robot_->mass(theta, q - s * qd, *data, Mm);
    Eigen::VectorXd h(n);
    robot_->bias(theta, q, qd, *data, h);
    const Eigen::VectorXd Mdot_qd = (Mp - Mm) / (2.0 * s) * qd;
    EXPECT_LT((Xi * theta - h + Mdot_qd).norm(), 1e-6 * (1.0 + h.norm())) << "trial " << trial;
  }
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return std::get<0>(info.param) +
         (std::get<1>(info.param) == Parameterisation::Full ? "_full" : "_base") +
         (std::get<2>(info.param) ? "_friction" : "");
}

INSTANTIATE_TEST_SUITE_P(Models, ModelMomentumRegressor,
                         ::testing::Combine(::testing::ValuesIn(modelNames()),
                                            ::testing::Values(Parameterisation::Full,
                                                              Parameterisation::Base),
                                            ::testing::Bool()),
                         caseName);

}  // namespace
}  // namespace apfc::rbd::test

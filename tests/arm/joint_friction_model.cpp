// The joint friction and armature decorator (joint_friction_model.hpp) over the iiwa14 and the
// planar 3R: the regressor identity with friction at the reference velocity, M symmetric positive
// definite, Mdot - 2C skew-symmetric, the parameter layout and names, and the URDF's nominal
// damping read by urdf/joint_dynamics.hpp.
#include "apfc/model/joint_friction_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/urdf/joint_dynamics.hpp"
#include "apfc/urdf/urdf_loader.hpp"

namespace apfc {
namespace {

std::string model(const std::string& f) { return std::string(APFC_MODELS_DIR) + "/" + f; }

struct Case {
  std::string urdf, tip;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.urdf; }

class JointFriction : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    chain = std::make_shared<const rbd::Chain>(
        urdf::loadChainFromUrdf(model(GetParam().urdf), "", GetParam().tip));
    n = chain->nq();
    rbd::ChainRobotModelOptions opt;
    opt.parameterisation = rbd::Parameterisation::Base;
    auto inner =
        std::make_shared<const rbd::ChainRobotModel>(chain, Eigen::Vector3d(0, 0, -9.81), opt);
    Vector armature = Vector::LinSpaced(n, 0.01, 0.002);
    JointFrictionParams prm = jointFrictionFromChain(*chain, armature, 0.05);
    prm.friction = Vector::LinSpaced(n, 0.1, 0.02);  // Coulomb levels to test with
    fm = std::make_unique<JointFrictionModel>(inner, prm);
    data = fm->createData();
    inner_data = fm->inner().createData();
  }
  std::shared_ptr<const rbd::Chain> chain;
  int n = 0;
  std::unique_ptr<JointFrictionModel> fm;
  std::unique_ptr<RobotData> data, inner_data;
};

TEST_P(JointFriction, LayoutNamesAndNominalValues) {
  const int li = fm->numInnerParameters();
  ASSERT_EQ(fm->numParameters(), li + 3 * n);
  const auto names = fm->parameterNames();
  ASSERT_EQ(static_cast<int>(names.size()), li + 3 * n);
  EXPECT_EQ(names[static_cast<std::size_t>(li)], "fv1");
  EXPECT_EQ(names[static_cast<std::size_t>(li + 1)], "fc1");
  EXPECT_EQ(names[static_cast<std::size_t>(li + 2)], "ia1");
  EXPECT_EQ(names.back(), "ia" + std::to_string(n));
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(fm->parameters()(li + 3 * k), chain->joint(k).damping);
    EXPECT_DOUBLE_EQ(fm->parameters()(li + 3 * k + 2), 0.01 + (0.002 - 0.01) * k / (n - 1));
  }
}

TEST_P(JointFriction, RegressorIdentityMassAndSkewProperty) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int l = fm->numParameters();
  Matrix Y(n, l), M(n, n), C(n, n), Mp(n, n), Mm(n, n);
  Vector G(n), h(n), tf(n);
  Vector theta = fm->parameters();
  theta.tail(3 * n) = Vector::LinSpaced(3 * n, 0.3, 0.05);  // distinct friction and armature
  for (int trial = 0; trial < 10; ++trial) {
    Vector q(n), qd(n), qrd(n), qrdd(n);
    for (int k = 0; k < n; ++k) {
      q(k) = u(rng);
      qd(k) = u(rng);
      qrd(k) = u(rng);
      qrdd(k) = u(rng);
    }
    fm->mass(theta, q, *data, M);
    fm->coriolis(theta, q, qd, *data, C);
    fm->gravity(theta, q, *data, G);
    const double scale = M.norm() + G.norm();
    // Y theta = M qr_dd + C qr_d + G + fv qr_d + fc tanh(qr_d / v_s)
    fm->regressor(q, qd, qrd, qrdd, *data, Y);
    fm->frictionTorque(theta, qrd, tf);
    EXPECT_LT((Y * theta - (M * qrdd + C * qrd + G + tf)).norm(), 1e-10 * scale);
    // with qr_d = qd, qr_dd = qdd: the plant's torque M qdd + bias(qd)
    fm->regressor(q, qd, qd, qrdd, *data, Y);
    fm->bias(theta, q, qd, *data, h);
    EXPECT_LT((Y * theta - (M * qrdd + h)).norm(), 1e-10 * scale);
    fm->frictionTorque(theta, qd, tf);
    EXPECT_LT((h - (C * qd + G + tf)).norm(), 1e-10 * scale);
    // M symmetric positive definite and above the rigid body's by the armature
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(M).eigenvalues()(0), 0.0);
    Matrix Mrb(n, n);
    fm->inner().mass(theta.head(fm->numInnerParameters()), q, *inner_data, Mrb);
    EXPECT_LT((M - Mrb - Matrix(theta.tail(3 * n)(Eigen::seqN(2, n, 3)).asDiagonal())).norm(),
              1e-14 * M.norm());
    // Mdot - 2C skew: Mdot by a central difference along qd (step s, error O(s^2))
    const double s = 1e-6;
    fm->mass(theta, q + s * qd, *data, Mp);
    fm->mass(theta, q - s * qd, *data, Mm);
    const Matrix N = (Mp - Mm) / (2.0 * s) - 2.0 * C;
    EXPECT_LT((N + N.transpose()).norm(), 1e-6 * (M.norm() + C.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Models, JointFriction,
                         ::testing::Values(Case{"iiwa14.urdf", "iiwa_link_ee"},
                                           Case{"planar3.urdf", ""}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.urdf.substr(0, info.param.urdf.find('.'));
                         });

TEST(JointDynamicsReader, IiwaDampingFromTheUrdf) {
  const auto dyn = urdf::readJointDynamics(model("iiwa14.urdf"), "base", "iiwa_link_ee");
  ASSERT_EQ(dyn.size(), 7u);
  for (const auto& j : dyn) {
    EXPECT_EQ(j.damping, 0.5) << j.name;
    EXPECT_EQ(j.friction, 0.0) << j.name;
    EXPECT_GT(j.effort, 0.0);
  }
  EXPECT_EQ(dyn[0].name, "iiwa_joint_1");
  EXPECT_EQ(dyn[0].effort, 320.0);
  const auto planar = urdf::readJointDynamics(model("planar3.urdf"));
  ASSERT_EQ(planar.size(), 3u);
  EXPECT_EQ(planar[0].damping, 0.0);
}

TEST(JointFrictionParams, Validation) {
  JointFrictionParams p;
  p.damping = Vector::Zero(2);
  p.friction = Vector::Zero(2);
  p.armature = Vector::Zero(3);
  EXPECT_THROW(p.validate(2), std::invalid_argument);
  p.armature = Vector::Constant(2, -1.0);
  EXPECT_THROW(p.validate(2), std::invalid_argument);
  p.armature = Vector::Zero(2);
  p.coulomb_velocity = 0.0;
  EXPECT_THROW(p.validate(2), std::invalid_argument);
  p.coulomb_velocity = 0.01;
  EXPECT_NO_THROW(p.validate(2));
}

TEST(JointFrictionScenario, RobotJointDynamicsPutsTheUrdfTermsInTheModel) {
  // robot.joint_dynamics: the URDF's damping (0.5 N m s on the iiwa), armature from the key
  const std::string file = std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table.yaml";
  const auto plain = loadScenario(file);
  const auto sc = loadScenario(file, {"robot.joint_dynamics=true", "robot.armature=0.01",
                                      "controller.theta_hat0_scale=1", "controller.Gamma1=10"});
  const int n = sc->model->nq(), l0 = plain->model->numParameters();
  ASSERT_EQ(sc->model->numParameters(), l0 + 3 * n);
  const Vector& th = sc->model->parameters();
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(th(l0 + 3 * k), 0.5);       // fv from <dynamics damping>
    EXPECT_EQ(th(l0 + 3 * k + 1), 0.0);   // fc (no friction in the URDF)
    EXPECT_EQ(th(l0 + 3 * k + 2), 0.01);  // ia from robot.armature
  }
  EXPECT_EQ(sc->model->parameterNames()[static_cast<std::size_t>(l0)], "fv1");
  // the armature on M's diagonal, the damping in the bias at qd
  auto d0 = plain->model->createData();
  auto d1 = sc->model->createData();
  Matrix M0(n, n), M1(n, n);
  const Vector q = sc->q0, qd = Vector::Constant(n, 0.3);
  plain->model->mass(plain->model->parameters(), q, *d0, M0);
  sc->model->mass(th, q, *d1, M1);
  EXPECT_LT((M1 - M0 - 0.01 * Matrix::Identity(n, n)).norm(), 1e-12 * M0.norm());
  Vector b0(n), b1(n);
  plain->model->bias(plain->model->parameters(), q, qd, *d0, b0);
  sc->model->bias(th, q, qd, *d1, b1);
  EXPECT_LT((b1 - b0 - 0.5 * qd).norm(), 1e-9 * b0.norm());
}

}  // namespace
}  // namespace apfc

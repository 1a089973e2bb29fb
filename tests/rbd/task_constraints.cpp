// Task-space constraints on the tool point of every model: J against finite differences of Phi,
// Jdot qd and the direct Jdot against finite differences of J along the motion, sensor Jacobian,
// stacking.
#include <gtest/gtest.h>

#include <cmath>

#include "apfc/constraint/jacobian_rate.hpp"
#include "apfc/constraint/task_line.hpp"
#include "apfc/constraint/task_plane.hpp"
#include "apfc/constraint/task_sphere.hpp"
#include "apfc/constraint/task_stacked.hpp"
#include "apfc/model/rbd/kinematics.hpp"
#include "rbd_test_support.hpp"

namespace apfc::test {
namespace {

using rbd::test::kFdStep;
using rbd::test::kFdTolerance;
using rbd::test::relativeError;

// Every kind of constraint on one model, placed near the tool point at a reference posture.
std::vector<std::pair<std::string, std::shared_ptr<const HolonomicConstraint>>> constraintsFor(
    const std::shared_ptr<const rbd::Chain>& chain) {
  rbd::ChainData data(*chain);
  rbd::test::StateSampler sample(*chain, 80);
  const Eigen::Vector3d p = rbd::forwardKinematics(*chain, data, sample.position()).p;
  auto plane =
      std::make_shared<TaskPlaneConstraint>(chain, Eigen::Vector3d(0.3, -0.2, 1.0), p.z() + 0.05);
  auto sphere =
      std::make_shared<TaskSphereConstraint>(chain, p + Eigen::Vector3d(0.2, 0.3, -0.1), 0.35);
  auto line = std::make_shared<TaskLineConstraint>(chain, p, Eigen::Vector3d(1.0, 0.5, -0.2));
  auto stacked = std::make_shared<StackedConstraint>(
      std::vector<std::shared_ptr<const HolonomicConstraint>>{plane, sphere, line});
  return {{"plane", plane}, {"sphere", sphere}, {"line", line}, {"stacked", stacked}};
}

class TaskConstraints : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = rbd::test::loadCase(GetParam()); }
  rbd::test::ModelCase model_;
};

TEST_P(TaskConstraints, DimensionsAndSensor) {
  const auto all = constraintsFor(model_.chain);
  const int dims[] = {1, 1, 2, 4};
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_EQ(all[k].second->dim(), dims[k]) << all[k].first;
    EXPECT_EQ(all[k].second->nq(), model_.chain->nq());
    EXPECT_EQ(all[k].second->sensorDim(), 3) << all[k].first;
  }
}

TEST_P(TaskConstraints, KeptPosesGiveTheBitsOfAFreshWorkspace) {
  // the workspace keeps the poses of the last q: interleaved calls at two configurations (and at
  // a q that differs in one bit) equal those on a fresh workspace, bit for bit
  rbd::test::StateSampler sample(*model_.chain, 83);
  const int n = model_.chain->nq();
  for (const auto& [name, c] : constraintsFor(model_.chain)) {
    auto kept = c->createData();
    const int r = c->dim();
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q1 = sample.position(), qd = sample.vector(1.0);
      Eigen::VectorXd q2 = q1;
      q2(trial % n) = std::nextafter(q2(trial % n), 10.0);
      for (const Eigen::VectorXd& q : {q1, q2, q1, q1}) {
        auto fresh = c->createData();
        Eigen::VectorXd a(r), b(r), ja(r), jb(r);
        Eigen::MatrixXd Ja(r, n), Jb(r, n), Sa(3, n), Sb(3, n);
        c->jdotQd(q, qd, *kept, ja);
        c->phi(q, *kept, a);
        c->jacobian(q, *kept, Ja);
        c->sensorJacobian(q, *kept, Sa);
        c->phi(q, *fresh, b);
        c->jacobian(q, *c->createData(), Jb);
        c->jdotQd(q, qd, *c->createData(), jb);
        c->sensorJacobian(q, *c->createData(), Sb);
        EXPECT_TRUE(a == b && Ja == Jb && ja == jb && Sa == Sb) << name << " trial " << trial;
      }
    }
  }
}

TEST_P(TaskConstraints, JacobianMatchesFiniteDifferencesOfPhi) {
  const int n = model_.chain->nq();
  rbd::test::StateSampler sample(*model_.chain, 81);
  for (const auto& [name, c] : constraintsFor(model_.chain)) {
    auto data = c->createData();
    const int r = c->dim();
    Eigen::MatrixXd J(r, n), J_fd(r, n);
    Eigen::VectorXd phi_p(r), phi_m(r);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = sample.position();
      c->jacobian(q, *data, J);
      for (int j = 0; j < n; ++j) {
        const Eigen::VectorXd e = kFdStep * Eigen::VectorXd::Unit(n, j);
        c->phi(q + e, *data, phi_p);
        c->phi(q - e, *data, phi_m);
        J_fd.col(j) = (phi_p - phi_m) / (2.0 * kFdStep);
      }
      EXPECT_LT(relativeError(J, J_fd), kFdTolerance) << name << " trial " << trial;
    }
  }
}

TEST_P(TaskConstraints, JdotQdMatchesFiniteDifferencesOfJacobian) {
  const int n = model_.chain->nq();
  rbd::test::StateSampler sample(*model_.chain, 82);
  for (const auto& [name, c] : constraintsFor(model_.chain)) {
    auto data = c->createData();
    const int r = c->dim();
    Eigen::MatrixXd Jp(r, n), Jm(r, n);
    Eigen::VectorXd jdqd(r);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = sample.position();
      const Eigen::VectorXd qd = sample.vector(2.0);
      c->jdotQd(q, qd, *data, jdqd);
      c->jacobian(q + kFdStep * qd, *data, Jp);
      c->jacobian(q - kFdStep * qd, *data, Jm);
      const Eigen::VectorXd fd = (Jp - Jm) * qd / (2.0 * kFdStep);
      EXPECT_LT(relativeError(jdqd, fd, qd.squaredNorm()), kFdTolerance)
          << name << " trial " << trial;
    }
  }
}

TEST_P(TaskConstraints, JacobianRateIsThePolarizationOfJdotQd) {
  // the direct Jdot (kinematics of q) against the 2 n-call polarization of Jdot qd (exact to
  // rounding), against Jdot qd itself and against finite differences of J along qd; "mixed" has
  // prismatic joints
  const int n = model_.chain->nq();
  rbd::test::StateSampler sample(*model_.chain, 84);
  for (const auto& [name, c] : constraintsFor(model_.chain)) {
    auto data = c->createData();
    const int r = c->dim();
    Eigen::MatrixXd Jd(r, n), Jpol(r, n), Jp(r, n), Jm(r, n);
    Eigen::VectorXd v(n), hp(r), hm(r), jdqd(r);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = sample.position(), qd = sample.vector(2.0);
      const auto* direct = dynamic_cast<const JacobianRate*>(c.get());
      ASSERT_TRUE(direct != nullptr && direct->directJacobianRate(q, qd, *data, Jd)) << name;
      jacobianRateByPolarization(*c, q, qd, *data, Jpol, v, hp, hm);
      EXPECT_LT((Jd - Jpol).norm(), 1e-12 * (1.0 + Jpol.norm())) << name << " trial " << trial;
      c->jdotQd(q, qd, *data, jdqd);
      EXPECT_LT((Jd * qd - jdqd).norm(), 1e-12 * (1.0 + jdqd.norm())) << name;
      c->jacobian(q + kFdStep * qd, *data, Jp);
      c->jacobian(q - kFdStep * qd, *data, Jm);
      const Eigen::MatrixXd fd = (Jp - Jm) / (2.0 * kFdStep);
      EXPECT_LT((Jd - fd).norm(), kFdTolerance * (1.0 + fd.norm())) << name << " trial " << trial;
    }
  }
}

TEST_P(TaskConstraints, SensorJacobianIsLinearTipJacobian) {
  const int n = model_.chain->nq();
  rbd::test::StateSampler sample(*model_.chain, 83);
  rbd::ChainData cd(*model_.chain);
  Eigen::MatrixXd J6(6, n), Js(3, n);
  const Eigen::VectorXd q = sample.position();
  rbd::tipJacobian(*model_.chain, cd, q, J6);
  for (const auto& [name, c] : constraintsFor(model_.chain)) {
    auto data = c->createData();
    c->sensorJacobian(q, *data, Js);
    EXPECT_EQ((Js - J6.topRows<3>()).norm(), 0.0) << name;
  }
}

TEST_P(TaskConstraints, PhiIsTheGeometricResidual) {
  const auto all = constraintsFor(model_.chain);
  rbd::test::StateSampler sample(*model_.chain, 84);
  const Eigen::VectorXd q = sample.position();
  rbd::ChainData cd(*model_.chain);
  const Eigen::Vector3d p = rbd::forwardKinematics(*model_.chain, cd, q).p;

  const auto& plane = static_cast<const TaskPlaneConstraint&>(*all[0].second);
  const auto& sphere = static_cast<const TaskSphereConstraint&>(*all[1].second);
  const auto& line = static_cast<const TaskLineConstraint&>(*all[2].second);
  Eigen::VectorXd v1(1), v2(2), v4(4);
  auto d0 = plane.createData();
  plane.phi(q, *d0, v1);
  EXPECT_NEAR(v1(0), plane.normal().dot(p) - plane.offset(), 1e-14);
  EXPECT_NEAR(plane.normal().norm(), 1.0, 1e-15);
  auto d1 = sphere.createData();
  sphere.phi(q, *d1, v1);
  EXPECT_NEAR(v1(0), (p - sphere.centre()).norm() - sphere.radius(), 1e-14);
  // the line residual is the distance to the line
  auto d2 = line.createData();
  line.phi(q, *d2, v2);
  const Eigen::Vector3d e = p - line.origin();
  EXPECT_NEAR(v2.norm(), (e - line.direction().dot(e) * line.direction()).norm(), 1e-14);
  EXPECT_LT((line.normals() * line.normals().transpose() - Eigen::Matrix2d::Identity()).norm(),
            1e-15);
  EXPECT_LT((line.normals() * line.direction()).norm(), 1e-15);
  // stacked = members one after the other
  auto d3 = all[3].second->createData();
  all[3].second->phi(q, *d3, v4);
  plane.phi(q, *d0, v1);
  EXPECT_EQ(v4(0), v1(0));
  line.phi(q, *d2, v2);
  EXPECT_EQ(v4.tail<2>(), v2);
}

INSTANTIATE_TEST_SUITE_P(Models, TaskConstraints, ::testing::ValuesIn(rbd::test::modelNames()));

TEST(TaskConstraintErrors, BadGeometryThrows) {
  const auto planar = rbd::test::loadCase("planar3");
  EXPECT_THROW(TaskPlaneConstraint(planar.chain, Eigen::Vector3d::Zero(), 0.0),
               std::invalid_argument);
  EXPECT_THROW(TaskSphereConstraint(planar.chain, Eigen::Vector3d::Zero(), -1.0),
               std::invalid_argument);
  EXPECT_THROW(TaskLineConstraint(planar.chain, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(StackedConstraint({}), std::invalid_argument);
  const auto iiwa = rbd::test::loadCase("iiwa14");
  auto a = std::make_shared<TaskPlaneConstraint>(planar.chain, Eigen::Vector3d::UnitX(), 0.0);
  auto b = std::make_shared<TaskPlaneConstraint>(iiwa.chain, Eigen::Vector3d::UnitX(), 0.0);
  EXPECT_THROW(StackedConstraint({a, b}), std::invalid_argument);
}

}  // namespace
}  // namespace apfc::test

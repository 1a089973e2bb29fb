// Chain model: parameter vector layout, body transforms and merges, and input validation.
#include "apfc/model/rbd/chain.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "rbd_test_support.hpp"

namespace apfc::rbd::test {
namespace {

Body sampleBody() {
  Body b;
  b.name = "b";
  b.mass = 2.0;
  b.com = Eigen::Vector3d(0.1, -0.2, 0.3);
  b.inertia << 0.05, 0.001, -0.002, 0.001, 0.04, 0.003, -0.002, 0.003, 0.03;
  return b;
}

TEST(Chain, InertialParametersAreAboutTheFrameOrigin) {
  const Body b = sampleBody();
  const Eigen::Matrix<double, 10, 1> pi = inertialParameters(b);
  EXPECT_DOUBLE_EQ(pi(0), 2.0);
  EXPECT_LT((pi.segment<3>(1) - 2.0 * b.com).norm(), 1e-15);
  // I_O = I_C + m (|c|^2 1 - c c^T): Ixx = I_C,xx + m (c_y^2 + c_z^2), Ixy = I_C,xy - m c_x c_y
  EXPECT_NEAR(pi(4), 0.05 + 2.0 * (0.04 + 0.09), 1e-15);
  EXPECT_NEAR(pi(5), 0.001 - 2.0 * (0.1 * -0.2), 1e-15);
  EXPECT_NEAR(pi(6), -0.002 - 2.0 * (0.1 * 0.3), 1e-15);
  EXPECT_NEAR(pi(7), 0.04 + 2.0 * (0.01 + 0.09), 1e-15);
  EXPECT_NEAR(pi(8), 0.003 - 2.0 * (-0.2 * 0.3), 1e-15);
  EXPECT_NEAR(pi(9), 0.03 + 2.0 * (0.01 + 0.04), 1e-15);
}

TEST(Chain, TransformAndMergeAgreeWithSpatialInertiaTransform) {
  // transformBody + inertialParameters equals the spatial inertia transform of the 10 parameters
  const Body b = sampleBody();
  Pose X;
  X.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.p = Eigen::Vector3d(0.4, -0.1, 0.2);
  const Inertia direct = toParent(X, inertiaFromParameters(inertialParameters(b)));
  const Inertia via = inertiaFromParameters(inertialParameters(transformBody(b, X)));
  EXPECT_NEAR(direct.m, via.m, 1e-15);
  EXPECT_LT((direct.h - via.h).norm(), 1e-15);
  EXPECT_LT((direct.I - via.I).norm(), 1e-14);
  // merging adds the parameter vectors
  const Body merged = mergeBodies(b, transformBody(b, X));
  const Eigen::Matrix<double, 10, 1> sum =
      inertialParameters(b) + inertialParameters(transformBody(b, X));
  EXPECT_LT((inertialParameters(merged) - sum).norm(), 1e-14);
}

TEST(Chain, ValidatesItsInput) {
  Joint j;
  j.name = "j";
  Body b = sampleBody();
  EXPECT_NO_THROW(Chain({j}, {b}));
  EXPECT_THROW(Chain({}, {}), std::invalid_argument);
  EXPECT_THROW(Chain({j, j}, {b}), std::invalid_argument);
  Joint zero_axis = j;
  zero_axis.axis.setZero();
  EXPECT_THROW(Chain({zero_axis}, {b}), std::invalid_argument);
  Joint bad_rotation = j;
  bad_rotation.placement.R(0, 0) = 2.0;
  EXPECT_THROW(Chain({bad_rotation}, {b}), std::invalid_argument);
  Body negative = b;
  negative.mass = -1.0;
  EXPECT_THROW(Chain({j}, {negative}), std::invalid_argument);
  Body asymmetric = b;
  asymmetric.inertia(0, 1) = 0.5;
  EXPECT_THROW(Chain({j}, {asymmetric}), std::invalid_argument);
  Joint limits = j;
  limits.lower = 1.0;
  limits.upper = -1.0;
  EXPECT_THROW(Chain({limits}, {b}), std::invalid_argument);
}

TEST(Chain, NormalisesAxes) {
  Joint j;
  j.axis = Eigen::Vector3d(0.0, 3.0, 4.0);
  const Chain chain({j}, {sampleBody()});
  EXPECT_LT((chain.joint(0).axis - Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 1e-15);
  EXPECT_LT((chain.kinematics(0).S.w - Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 1e-15);
}

}  // namespace
}  // namespace apfc::rbd::test

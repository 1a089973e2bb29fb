// A random arm of the suite's generator (model/rbd/random_chain.hpp) with its chain model (full
// parameters, gravity along -z) and its task plane, for the tests of the adaptation laws on an arm
// nobody tuned; and the smooth joint motion about its start that those tests drive it with.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/random_chain.hpp"

namespace apfc::test {

struct ArmOnPlane {
  explicit ArmOnPlane(std::uint64_t seed)
      : arm(rbd::randomArm(seed)),
        chain(std::make_shared<const rbd::Chain>(arm.chain)),
        model(chain, Eigen::Vector3d(0, 0, -9.81)),
        plane(chain, Eigen::Vector3d(0, 0, -1), arm.plane_offset),
        n(model.nq()),
        l(model.numParameters()) {}

  // q_j = q0_j + 0.3 sin((1 + 0.3 j) t) and its rate, j = 0 .. n - 1
  void motion(double t, Vector& q, Vector& qd) const {
    for (int j = 0; j < n; ++j) {
      const double w = 1.0 + 0.3 * j;
      q(j) = arm.q0(j) + 0.3 * std::sin(w * t);
      qd(j) = 0.3 * w * std::cos(w * t);
    }
  }

  rbd::RandomArm arm;
  std::shared_ptr<const rbd::Chain> chain;
  rbd::ChainRobotModel model;  // full parameters (ChainRobotModelOptions' default)
  TaskPlaneConstraint plane;
  int n, l;
};

}  // namespace apfc::test

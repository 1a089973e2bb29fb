// An unknown payload on the tool: a rigid body welded to the tool frame, known to the plant only
// (docs/contact-tasks.md). The controller's adapted model absorbs it through theta_hat; these
// functions give the plant's parameter shift, i.e. the true theta of arm + payload:
//
//   theta_true = theta_arm + payloadShift(model, payload)
//
// The payload's 10 inertial parameters in the last body's frame (chain.hpp's order and convention,
// inertia about the body origin) add to the last link's: the dynamics are linear in them, so M, C
// and G of arm + payload are those of the shifted vector exactly. In the base parameterisation the
// shift is mapped by fullToBase (linear). For the MuJoCo plant see mujoco/payload.hpp.
#pragma once

#include <Eigen/Core>

#include "apfc/core/types.hpp"

namespace apfc {

namespace rbd {
class ChainRobotModel;
}
class TwoLinkModel;

struct Payload {
  double mass = 0.0;                                  // [kg], >= 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // centre of mass in the tool frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, tool axes
                                                      // [kg m^2], symmetric positive semidefinite
};

// Throws std::invalid_argument on a negative or non-finite mass or an inertia that is not
// symmetric positive semidefinite (or violates the triangle inequality of principal moments).
void validatePayload(const Payload& payload);

// Shift of theta (l) for a chain: the payload in the chain's tip frame (Chain::tipOffset()).
Vector payloadShift(const rbd::ChainRobotModel& model, const Payload& payload);

// Shift of theta (5) for the two-link arm in its base parameterisation: the tool frame at the tip
// of link 2 (x along the link, z along the joint axes); the planar model needs com.y() = 0 and
// uses inertia(2, 2). Throws std::invalid_argument for the masses parameterisation or com.y() != 0.
Vector payloadShift(const TwoLinkModel& model, const Payload& payload);

}  // namespace apfc

// The per-joint <dynamics damping friction> and <limit effort> of a URDF chain, for the joint
// friction model (model/joint_friction_model.hpp) and the MuJoCo model's joint damping and
// frictionloss. Target apfc::urdf.
#pragma once

#include <string>
#include <vector>

#include "apfc/model/rbd/chain.hpp"

namespace apfc::urdf {

// One moving joint of the chain, base to tip.
struct JointDynamics {
  std::string name;
  double damping = 0.0;   // viscous coefficient [N m s/rad or N s/m], >= 0 (0 when absent)
  double friction = 0.0;  // Coulomb level [N m or N], >= 0 (0 when absent)
  double effort = 0.0;    // effort limit [N m or N], > 0, infinite when absent
};

// The moving joints of the chain of file between base and tip (as loadChainFromUrdf: defaults and
// errors alike), in chain order. Allocates; throws std::runtime_error "<file>: ...: ...".
std::vector<JointDynamics> readJointDynamics(const std::string& file, const std::string& base = "",
                                             const std::string& tip = "");

// The same, of an already loaded chain.
std::vector<JointDynamics> jointDynamics(const rbd::Chain& chain);

}  // namespace apfc::urdf

#include "apfc/urdf/joint_dynamics.hpp"

#include "apfc/urdf/urdf_loader.hpp"

namespace apfc::urdf {

std::vector<JointDynamics> jointDynamics(const rbd::Chain& chain) {
  std::vector<JointDynamics> out;
  out.reserve(chain.joints().size());
  for (const rbd::Joint& j : chain.joints())
    out.push_back({j.name, j.damping, j.friction, j.effort});
  return out;
}

std::vector<JointDynamics> readJointDynamics(const std::string& file, const std::string& base,
                                             const std::string& tip) {
  // the loader reads <dynamics> and <limit> with the chain walk, the checks and the merging
  return jointDynamics(loadChainFromUrdf(file, base, tip));
}

}  // namespace apfc::urdf

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apfc/mujoco/mujoco_plant.hpp"
#include "mujoco_detail.hpp"

namespace apfc {

using namespace mujoco_detail;

std::vector<std::string> MujocoPlantOptions::violations() const {
  std::vector<std::string> v;
  auto bad = [&v](const std::string& key, const std::string& what) {
    v.push_back(key + ": " + what);
  };
  if (model.empty()) bad("model", "expected the path of an MJCF or URDF file");
  for (size_t i = 0; i < joint_dynamics.size(); ++i) {
    const JointDynamics& jd = joint_dynamics[i];
    if (jd.joint.empty()) bad("joint_dynamics", "expected a joint name in entry " + fmt(i + 1.0));
    if (!(jd.damping >= 0.0 && std::isfinite(jd.damping)))
      bad("joint_dynamics", "expected damping >= 0 for '" + jd.joint + "', got " + fmt(jd.damping));
    if (!(jd.frictionloss >= 0.0 && std::isfinite(jd.frictionloss)))
      bad("joint_dynamics",
          "expected frictionloss >= 0 for '" + jd.joint + "', got " + fmt(jd.frictionloss));
    for (size_t k = 0; k < i; ++k)
      if (joint_dynamics[k].joint == jd.joint)
        bad("joint_dynamics", "joint '" + jd.joint + "' is given twice");
  }
  for (size_t i = 0; i < armature.size(); ++i)
    if (!(armature[i] >= 0.0 && std::isfinite(armature[i]))) {
      bad("armature", "expected entries >= 0, got " + fmt(armature[i]) + " (joint " +
                          std::to_string(i + 1) + ")");
      break;
    }
  if (timestep && !(*timestep > 0.0 && std::isfinite(*timestep)))
    bad("timestep", "expected a number > 0, got " + fmt(*timestep));
  if (solver_tolerance && !(*solver_tolerance > 0.0))
    bad("solver_tolerance", "expected a number > 0, got " + fmt(*solver_tolerance));
  if (solver_iterations && *solver_iterations < 1)
    bad("solver_iterations", "expected an integer >= 1, got " + std::to_string(*solver_iterations));
  if (tool_geom.empty()) bad("tool_geom", "expected a geom name");
  if (equality.empty() && table_geom.empty()) bad("table_geom", "expected a geom name");
  if (!normal.allFinite() || std::abs(normal.norm() - 1.0) > 1e-9)
    bad("normal", "expected a unit vector");
  if (!table_shift.allFinite()) bad("table_shift", "expected finite numbers");
  if (solref) {
    const auto& s = *solref;
    const bool standard = s[0] > 0.0 && s[1] > 0.0;
    const bool direct = s[0] < 0.0 && s[1] <= 0.0;
    if (!(standard || direct))
      bad("solref",
          "expected (timeconst > 0, dampratio > 0) or (-stiffness < 0, -damping <= 0), "
          "got (" +
              fmt(s[0]) + ", " + fmt(s[1]) + ")");
  }
  if (solimp) {
    const auto& s = *solimp;
    if (!(s[0] > 0.0 && s[0] <= s[1] && s[1] < 1.0))
      bad("solimp", "expected 0 < dmin <= dmax < 1, got dmin " + fmt(s[0]) + ", dmax " + fmt(s[1]));
    if (!(s[2] >= 0.0)) bad("solimp", "expected width >= 0, got " + fmt(s[2]));
    if (!(s[3] > 0.0 && s[3] < 1.0)) bad("solimp", "expected 0 < midpoint < 1, got " + fmt(s[3]));
    if (!(s[4] >= 1.0)) bad("solimp", "expected power >= 1, got " + fmt(s[4]));
  }
  if (friction)
    for (double f : *friction)
      if (!(f >= 0.0 && std::isfinite(f))) bad("friction", "expected numbers >= 0, got " + fmt(f));
  if (condim && !(*condim == 1 || *condim == 3 || *condim == 4 || *condim == 6))
    bad("condim", "expected 1, 3, 4 or 6, got " + std::to_string(*condim));
  if (!equality.empty() && (friction || condim))
    bad(friction ? "friction" : "condim",
        "applies to the unilateral contact only (equality is set)");
  if (!(contact_loss_timeout > 0.0))
    bad("contact_loss_timeout", "expected a number > 0 (inf: never)");
  if (!(bilateral_tolerance > 0.0)) bad("bilateral_tolerance", "expected a number > 0");
  return v;
}

}  // namespace apfc

// Seeded random serial arms with a reachable contact task, for suites over arms nobody tuned
// (issue 11). Each arm has 3 to 7 revolute joints; link k is a solid cylinder along the z axis of
// its frame, of length 0.1..0.5 m, radius 0.02..0.05 m and mass 0.2..5 kg (so its inertia is
// physically consistent: pseudo-inertia positive definite); joint 1 turns about z, joint 2 about
// y, the others about an axis drawn from {x, y, z} of their frame. The task: the tool point (the
// end of the last link) presses down on a horizontal plane (normal -z) or into a spherical bowl
// (a circle of latitude 45 degrees below the sphere's centre), tracing a circle on it, lambda > 0;
// the circle's radius is 5 % of the reach. The start posture is checked to reach 256 points of
// the circle by continuation, solved as the scenario loader solves a task (damped least squares
// with the null-space pull to the start posture), with the Jacobian's smallest singular value
// above 0.02 m at each (otherwise the draw is repeated with the next random numbers).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "apfc/model/rbd/chain.hpp"

namespace apfc::rbd {

struct RandomArm {
  std::uint64_t seed = 0;
  Chain chain;             // the arm as loaded from urdf (same numbers)
  std::string urdf;        // URDF text, robot name "random_arm_<seed>", base "base", tip "tool"
  bool sphere = false;     // task surface: sphere (true) or plane with normal -z
  Eigen::Vector3d centre;  // circle centre (base frame) [m]
  double radius = 0.0;     // circle radius [m]
  Eigen::Vector3d sphere_centre;  // sphere: its centre [m]
  double sphere_radius = 0.0;     // sphere: its radius [m]
  double plane_offset = 0.0;      // plane: Phi = -z - plane_offset
  Vector q0;                      // posture at the circle's start (t = 0), reaching it
  std::vector<Vector> lap;        // postures at 16 equally spaced points of the circle
  double period = 4.0;            // one lap [s]
  double lambda_d = 5.0;          // pressing force [N]

  // Scenario YAML with only robot, constraint, trajectory, force and controller type (the
  // sensorless law); urdf_path is the path written for robot.urdf.
  std::string scenarioYaml(const std::string& urdf_path) const;
};

// The arm of seed (same seed, same arm). Allocates.
RandomArm randomArm(std::uint64_t seed);

}  // namespace apfc::rbd

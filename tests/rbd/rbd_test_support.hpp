// Shared fixtures of the rigid-body-dynamics tests: the models every generic suite runs over,
// seeded random states, finite-difference helpers and temporary files.
#pragma once

#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "apfc/model/rbd/chain.hpp"
#include "apfc/urdf/urdf_loader.hpp"

#ifndef APFC_MODELS_DIR
#error "APFC_MODELS_DIR must point to the project's models/ directory"
#endif

namespace apfc::rbd::test {

inline std::string modelPath(const std::string& file) {
  return std::string(APFC_MODELS_DIR) + "/" + file;
}

// A per-process temporary directory, removed when the test binary exits.
class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("apfc_rbd_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A file in the temporary directory, written with contents; returns its path.
inline std::string writeTempFile(const std::string& name, const std::string& contents) {
  static const TempDir dir;
  const std::filesystem::path file = dir.path() / name;
  std::ofstream(file) << contents;
  return file.string();
}

// A chain exercising what iiwa14 and planar3 do not: tilted revolute axes, prismatic joints, a
// continuous joint, rotated placements and inertial frames, full inertia tensors, links welded
// through fixed joints on the path (l2b) and on a side branch (l3_side), a link welded to the
// ground (pedestal) and a rotated tool frame.
inline const char* kMixedUrdf = R"(<?xml version="1.0"?>
<robot name="mixed">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="pedestal"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0.1"/><mass value="3"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/><child link="l1"/>
    <origin xyz="0 0.05 0.2" rpy="0.3 -0.2 0.1"/>
    <axis xyz="0.2 0.3 0.9"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.05 0.02 0.15" rpy="0.4 0.1 -0.3"/><mass value="2.5"/>
      <inertia ixx="0.03" ixy="0.002" ixz="-0.001" iyy="0.025" iyz="0.003" izz="0.015"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.3" rpy="-0.5 0.2 0.7"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-0.4" upper="0.4" effort="200" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0 0.1 0.05" rpy="0 0.3 0"/><mass value="1.8"/>
      <inertia ixx="0.02" ixy="-0.001" ixz="0" iyy="0.018" iyz="0.001" izz="0.01"/></inertial>
  </link>
  <joint name="l2_flange" type="fixed">
    <parent link="l2"/><child link="l2b"/>
    <origin xyz="0.02 0.2 -0.05" rpy="0.2 0.5 -0.1"/>
  </joint>
  <link name="l2b">
    <inertial><origin xyz="0.03 0 0.02" rpy="0.1 0 0.2"/><mass value="0.7"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0005" iyy="0.005" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="l2b"/><child link="l3"/>
    <origin xyz="0 0 0.12" rpy="1.2 0 0.4"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.2 0.01 0" rpy="0 0 0.2"/><mass value="1.2"/>
      <inertia ixx="0.002" ixy="0.0003" ixz="0" iyy="0.015" iyz="0" izz="0.014"/></inertial>
  </link>
  <joint name="side" type="fixed">
    <parent link="l3"/><child link="l3_side"/>
    <origin xyz="0.1 -0.08 0.03" rpy="0.7 0 0"/>
  </joint>
  <link name="l3_side">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.4"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.4 0 0" rpy="0 -0.3 0.2"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="4"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0.1 0.02 -0.01" rpy="0.3 0.2 0.1"/><mass value="0.6"/>
      <inertia ixx="0.0007" ixy="0.0001" ixz="0" iyy="0.003" iyz="0.0001" izz="0.0028"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="l4"/><child link="tool"/>
    <origin xyz="0.15 0.02 0.05" rpy="0.3 -0.4 0.5"/>
  </joint>
  <link name="tool"/>
</robot>
)";

// One model of the generic suites with a gravity vector that loads every joint.
struct ModelCase {
  std::string name;
  std::shared_ptr<const Chain> chain;
  Eigen::Vector3d gravity;
};

inline ModelCase loadCase(const std::string& name) {
  if (name == "iiwa14") {
    return {name, std::make_shared<const Chain>(urdf::loadChainFromUrdf(modelPath("iiwa14.urdf"))),
            Eigen::Vector3d(0.0, 0.0, -9.81)};
  }
  if (name == "planar3") {
    // a vertical plane: gravity along -y of the base, in the plane of motion
    return {name, std::make_shared<const Chain>(urdf::loadChainFromUrdf(modelPath("planar3.urdf"))),
            Eigen::Vector3d(0.0, -9.81, 0.0)};
  }
  const std::string file = writeTempFile("mixed.urdf", kMixedUrdf);
  return {name, std::make_shared<const Chain>(urdf::loadChainFromUrdf(file)),
          Eigen::Vector3d(0.8, -1.1, -9.7)};
}

inline const std::vector<std::string>& modelNames() {
  static const std::vector<std::string> names = {"iiwa14", "planar3", "mixed"};
  return names;
}

// Seeded random joint states: positions inside the limits (+-pi or +-1 m when unlimited),
// velocities and accelerations uniform in +-scale.
class StateSampler {
 public:
  StateSampler(const Chain& chain, std::uint64_t seed) : chain_(chain), rng_(seed) {}

  Eigen::VectorXd position() {
    Eigen::VectorXd q(chain_.nq());
    for (int i = 0; i < chain_.nq(); ++i) {
      const Joint& j = chain_.joint(i);
      const double fallback = j.type == JointType::Revolute ? 3.14159265358979 : 1.0;
      const double lo = std::isfinite(j.lower) ? j.lower : -fallback;
      const double hi = std::isfinite(j.upper) ? j.upper : fallback;
      q(i) = lo + (hi - lo) * uniform_(rng_);
    }
    return q;
  }

  Eigen::VectorXd vector(double scale) {
    Eigen::VectorXd x(chain_.nq());
    for (int i = 0; i < chain_.nq(); ++i) x(i) = scale * (2.0 * uniform_(rng_) - 1.0);
    return x;
  }

 private:
  const Chain& chain_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// Relative difference |a - b| / max(|b|, floor), Frobenius norms.
template <typename A, typename B>
double relativeError(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                     double floor = 1e-12) {
  return (a - b).norm() / std::max(b.norm(), floor);
}

// Central finite-difference step and the resulting tolerance factor: truncation O(h^2) and
// rounding O(eps / h) balance near h = 1e-5 for unit-scale functions; with h = 1e-6 the rounding
// term eps / h ~ 2e-10 dominates, so 1e-7 relative leaves a margin of several hundred.
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 1e-7;

}  // namespace apfc::rbd::test

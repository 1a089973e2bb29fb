#include "apfc/model/rbd/random_chain.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "apfc/model/rbd/kinematics.hpp"

namespace apfc::rbd {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Draw {
  std::vector<Joint> joints;
  std::vector<Body> bodies;
  std::vector<double> length, rad;
  std::vector<int> axis;  // 0 x, 1 y, 2 z
};

Draw drawArm(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Draw d;
  const int n = 3 + static_cast<int>(u(rng) * 5.0 - 1e-12);
  for (int k = 0; k < n; ++k) {
    const double L = 0.1 + 0.4 * u(rng), r = 0.02 + 0.03 * u(rng), m = 0.2 + 4.8 * u(rng);
    const int ax = k == 0 ? 2 : k == 1 ? 1 : static_cast<int>(u(rng) * 3.0 - 1e-12);
    Joint j;
    j.name = "joint" + std::to_string(k + 1);
    j.axis = Eigen::Vector3d::Unit(ax);
    j.placement.p = Eigen::Vector3d(0.0, 0.0, k == 0 ? 0.1 : d.length.back());
    j.lower = -kPi;
    j.upper = kPi;
    j.effort = 200.0;
    Body b;
    b.name = "link" + std::to_string(k + 1);
    b.mass = m;
    b.com = Eigen::Vector3d(0.0, 0.0, 0.5 * L);
    // solid cylinder along z: Ixx = Iyy = m (3 r^2 + L^2) / 12, Izz = m r^2 / 2
    const double ixx = m * (3.0 * r * r + L * L) / 12.0;
    b.inertia = Eigen::Vector3d(ixx, ixx, 0.5 * m * r * r).asDiagonal();
    d.joints.push_back(j);
    d.bodies.push_back(b);
    d.length.push_back(L);
    d.rad.push_back(r);
    d.axis.push_back(ax);
  }
  return d;
}

// Damped least squares for the tool point with the null-space pull to the posture that the
// loader's task inverse kinematics uses (trajectory/task_space_reference.cpp: k_null 0.5, damping
// 1e-6 m); true when it converges to 1e-10 m.
bool solvePoint(const Chain& c, ChainData& data, const Eigen::Vector3d& target,
                const Vector& posture, Vector& q) {
  const int n = c.nq();
  Matrix J(6, n);
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d e = target - forwardKinematics(c, data, q).p;
    tipJacobian(c, data, q, J);
    const Matrix Jp = J.topRows(3);
    const Matrix A = Jp * Jp.transpose() + 1e-12 * Matrix::Identity(3, 3);
    const Matrix Jpinv = Jp.transpose() * A.ldlt().solve(Matrix::Identity(3, 3));
    const Vector pull = 0.5 * (posture - q);
    const Vector dq = Jpinv * e + pull - Jpinv * (Jp * pull);
    if (e.norm() < 1e-10 && dq.norm() < 1e-9) return true;
    q += dq;
  }
  return false;
}

}  // namespace

RandomArm randomArm(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int attempt = 0;; ++attempt) {
    Draw d = drawArm(rng);
    const int n = static_cast<int>(d.joints.size());
    Pose tip;
    tip.p = Eigen::Vector3d(0.0, 0.0, d.length.back());
    Chain chain(d.joints, d.bodies, tip, "base", "tool");
    ChainData data(chain);
    // a posture away from the stretched-out singularity, the tool's height free
    Vector q(n);
    for (int k = 0; k < n; ++k) q(k) = (k == 1 ? 0.6 : k == 2 ? 0.9 : 0.5) * (2.0 * u(rng) - 1.0);
    q(1) = 0.3 + 0.6 * u(rng);
    Matrix J(6, n);
    tipJacobian(chain, data, q, J);
    const double smin = Eigen::JacobiSVD<Matrix>(J.topRows(3)).singularValues()(2);
    double reach = 0.1;
    for (double L : d.length) reach += L;
    const Eigen::Vector3d p0 = forwardKinematics(chain, data, q).p;
    if (smin < 0.02 || p0.z() < 0.05) continue;

    RandomArm arm{seed, chain, "", false, {}, 0.05 * reach, {}, 0.0, 0.0, q, {}};
    arm.sphere = u(rng) < 0.5;
    // the circle in the horizontal plane through p0, starting at p0 (t = 0: c + R u, u = x)
    arm.centre = p0 - arm.radius * Eigen::Vector3d::UnitX();
    if (arm.sphere) {
      // a circle of latitude of a bowl: the sphere's centre above the circle's by its radius, so
      // that the tool presses down into the bowl with lambda > 0 (as on the plane)
      arm.sphere_centre = arm.centre + arm.radius * Eigen::Vector3d::UnitZ();
      arm.sphere_radius = std::sqrt(2.0) * arm.radius;
    } else {
      arm.plane_offset = -p0.z();
    }
    // reachability: 256 points of the circle by continuation from q0, solved as the loader
    // solves the task (null-space pull to q0), every one away from a singularity; every 16th
    // posture is kept
    Vector qk = q;
    bool ok = true;
    arm.lap.clear();
    for (int s = 1; s <= 256 && ok; ++s) {
      const double a = 2.0 * kPi * s / 256.0;
      const Eigen::Vector3d target =
          arm.centre + arm.radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      ok = solvePoint(chain, data, target, q, qk);
      if (s % 16 == 0) arm.lap.push_back(qk);
      if (ok) {
        tipJacobian(chain, data, qk, J);
        ok = Eigen::JacobiSVD<Matrix>(J.topRows(3)).singularValues()(2) > 0.02;
      }
    }
    if (!ok && attempt < 100) continue;

    // the URDF text of the same numbers
    std::ostringstream os;
    os.precision(17);
    os << "<?xml version=\"1.0\"?>\n<robot name=\"random_arm_" << seed << "\">\n"
       << "  <link name=\"base\"/>\n";
    const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
    for (int k = 0; k < n; ++k) {
      const Body& b = d.bodies[static_cast<std::size_t>(k)];
      os << "  <joint name=\"" << d.joints[static_cast<std::size_t>(k)].name
         << "\" type=\"revolute\">\n    <parent link=\"" << (k == 0 ? "base" : d.bodies[k - 1].name)
         << "\"/>\n    <child link=\"" << b.name << "\"/>\n    <origin xyz=\"0 0 "
         << d.joints[static_cast<std::size_t>(k)].placement.p.z() << "\" rpy=\"0 0 0\"/>\n"
         << "    <axis xyz=\"" << axes[d.axis[static_cast<std::size_t>(k)]] << "\"/>\n"
         << "    <limit lower=\"" << -kPi << "\" upper=\"" << kPi
         << "\" effort=\"200\" velocity=\"10\"/>\n  </joint>\n"
         << "  <link name=\"" << b.name << "\">\n    <inertial>\n      <origin xyz=\"0 0 "
         << b.com.z() << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << b.mass << "\"/>\n"
         << "      <inertia ixx=\"" << b.inertia(0, 0) << "\" ixy=\"0\" ixz=\"0\" iyy=\""
         << b.inertia(1, 1) << "\" iyz=\"0\" izz=\"" << b.inertia(2, 2) << "\"/>\n"
         << "    </inertial>\n  </link>\n";
    }
    os << "  <joint name=\"tool_joint\" type=\"fixed\">\n    <parent link=\""
       << d.bodies.back().name << "\"/>\n    <child link=\"tool\"/>\n    <origin xyz=\"0 0 "
       << d.length.back() << "\" rpy=\"0 0 0\"/>\n  </joint>\n  <link name=\"tool\"/>\n</robot>\n";
    arm.urdf = os.str();
    return arm;
  }
}

std::string RandomArm::scenarioYaml(const std::string& urdf_path) const {
  std::ostringstream os;
  os.precision(12);
  auto vec = [&os](const auto& v) {
    os << "[";
    for (Eigen::Index k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v(k);
    os << "]";
  };
  os << "name: random_arm_" << seed << "\nrobot:\n  type: urdf\n  urdf: " << urdf_path
     << "\n  base: base\n  tip: tool\n  gravity: [0.0, 0.0, -9.81]\nconstraint:\n";
  if (sphere) {
    os << "  type: sphere\n  center: ";
    vec(sphere_centre);
    os << "\n  radius: " << sphere_radius << "\n";
  } else {
    os << "  type: plane\n  normal: [0.0, 0.0, -1.0]\n  offset: " << plane_offset << "\n";
  }
  os << "trajectory:\n  type: task\n  path: circle\n  center: ";
  vec(centre);
  os << "\n  u: [1.0, 0.0, 0.0]\n  v: [0.0, 1.0, 0.0]\n  radius: " << radius
     << "\n  period: " << period << "\n  posture: ";
  vec(q0);
  os << "\nforce:\n  lambda_d: [" << lambda_d << "]\ncontroller:\n  type: paper_model_multiplier\n";
  return os.str();
}

}  // namespace apfc::rbd

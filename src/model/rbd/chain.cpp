#include "apfc/model/rbd/chain.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace apfc::rbd {

Eigen::Matrix<double, 10, 1> inertialParameters(const Body& body) {
  // rotational inertia about the frame origin by the parallel-axis theorem
  const Eigen::Vector3d& c = body.com;
  const Eigen::Matrix3d I_O =
      body.inertia +
      body.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  Eigen::Matrix<double, 10, 1> pi;
  pi << body.mass, body.mass * c.x(), body.mass * c.y(), body.mass * c.z(), I_O(0, 0), I_O(0, 1),
      I_O(0, 2), I_O(1, 1), I_O(1, 2), I_O(2, 2);
  return pi;
}

Body transformBody(const Body& b, const Pose& X_AB) {
  Body out;
  out.name = b.name;
  out.mass = b.mass;
  out.com = X_AB.R * b.com + X_AB.p;
  out.inertia = X_AB.R * b.inertia * X_AB.R.transpose();
  return out;
}

Body mergeBodies(const Body& a, const Body& b) {
  Body out;
  out.name = a.name;
  out.mass = a.mass + b.mass;
  if (!(out.mass > 0.0)) return out;
  // common centre of mass, then each inertia shifted to it (parallel-axis theorem)
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  auto shift = [&out](const Body& x) {
    const Eigen::Vector3d d = x.com - out.com;
    return Eigen::Matrix3d(
        x.inertia + x.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  out.inertia = shift(a) + shift(b);
  return out;
}

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("Chain: " + what); }

}  // namespace

Chain::Chain(std::vector<Joint> joints, std::vector<Body> bodies, Pose tip, std::string base_name,
             std::string tip_name)
    : joints_(std::move(joints)),
      bodies_(std::move(bodies)),
      tip_(std::move(tip)),
      base_name_(std::move(base_name)),
      tip_name_(std::move(tip_name)) {
  const std::size_t n = joints_.size();
  if (n == 0) fail("a chain needs at least one joint");
  if (bodies_.size() != n) {
    fail(std::to_string(n) + " joints but " + std::to_string(bodies_.size()) + " bodies");
  }
  auto orthonormal = [](const Eigen::Matrix3d& R) {
    return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
           R.determinant() > 0.0;
  };
  if (!orthonormal(tip_.R) || !tip_.p.allFinite()) fail("tip offset: not a rigid transform");

  kin_.resize(n);
  pi_.resize(static_cast<Eigen::Index>(10 * n));
  for (std::size_t i = 0; i < n; ++i) {
    Joint& j = joints_[i];
    const std::string jname = "joint '" + j.name + "'";
    if (!orthonormal(j.placement.R) || !j.placement.p.allFinite()) {
      fail(jname + ": placement is not a rigid transform");
    }
    const double axis_norm = j.axis.norm();
    if (!(axis_norm > 1e-12) || !j.axis.allFinite()) fail(jname + ": axis must be nonzero");
    j.axis /= axis_norm;
    if (!(j.lower <= j.upper)) fail(jname + ": lower limit above upper limit");
    if (!(j.damping >= 0.0) || !(j.friction >= 0.0)) {
      fail(jname + ": damping and friction must be >= 0");
    }

    Body& b = bodies_[i];
    const std::string bname = "body '" + b.name + "'";
    if (!(b.mass >= 0.0) || !std::isfinite(b.mass)) fail(bname + ": mass must be finite, >= 0");
    if (!b.com.allFinite() || !b.inertia.allFinite()) fail(bname + ": non-finite inertia");
    if ((b.inertia - b.inertia.transpose()).norm() > 1e-9 * (1.0 + b.inertia.norm())) {
      fail(bname + ": inertia tensor must be symmetric");
    }
    b.inertia = 0.5 * (b.inertia + b.inertia.transpose());

    // Rodrigues: Rot(a, q) = 1 + sin q [a]x + (1 - cos q) [a]x^2, premultiplied by R_PJ once here
    JointKinematics& k = kin_[i];
    const Eigen::Matrix3d K = skew(j.axis);
    k.type = j.type;
    k.R0 = j.placement.R;
    k.p0 = j.placement.p;
    k.RK = k.R0 * K;
    k.RK2 = k.RK * K;
    k.Ra = k.R0 * j.axis;
    k.S = j.type == JointType::Revolute ? Motion{j.axis, Eigen::Vector3d::Zero()}
                                        : Motion{Eigen::Vector3d::Zero(), j.axis};
    pi_.segment<10>(static_cast<Eigen::Index>(10 * i)) = rbd::inertialParameters(b);
  }
}

ChainData::ChainData(const Chain& model)
    : kin(ChainKinematicsSharing::acquire(model)),
      X(kin->X),
      oX(kin->oX),
      oXtip(kin->oXtip),
      Sx(kin->Sx) {
  const auto n = static_cast<std::size_t>(model.nq());
  v.resize(n);
  w.resize(n);
  a.resize(n);
  f.resize(n);
  h.resize(n);
  inertia.resize(n);
  zero = Vector::Zero(model.nq());
}

}  // namespace apfc::rbd

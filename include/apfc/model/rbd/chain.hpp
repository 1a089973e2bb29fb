// Immutable model of a fixed-base serial chain of n revolute or prismatic joints, and the
// workspace ChainData its algorithms use (Pinocchio-style model/data split).
//
// Frames. The base frame (frame 0, "world" for every algorithm) is the chain's root link. Body i
// (i = 0..n-1) is the rigid body moved by joint i; its frame is the joint frame J_i displaced by
// the joint motion, so at q_i = 0 it coincides with J_i. Joint i sits at a fixed placement X_PJ
// (pose of J_i in the frame of body i-1, or of the base for i = 0) and moves about / along a unit
// axis given in J_i (equally in body i, since the motion leaves the axis fixed):
//   revolute:  R_i(q) = R_PJ Rot(axis, q),  p_i = p_PJ
//   prismatic: R_i(q) = R_PJ,               p_i = p_PJ + R_PJ axis q
// Fixed joints of a URDF are merged away: their placement folds into the next joint's placement (or
// into the tip offset) and the link's inertia into the body it is welded to. The tip (tool) frame
// is a fixed pose in the frame of the last body.
//
// Inertial parameters. Body i carries mass m, centre of mass c and rotational inertia I_C about c,
// all in body i's frame. The algorithms take the linear 10-vector per body (Atkeson, An
// and Hollerbach 1986; Featherstone 2008, ch. 2)
//   pi_i = [m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]
// with the inertia entries those of I_O = I_C + m (|c|^2 1 - c c^T), the rotational inertia about
// the BODY FRAME ORIGIN (not the centre of mass), Ixy the tensor entry (I_O)_xy = -sum m x y.
// Stacked over the bodies this is the full parameter vector pi (10 n).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "apfc/core/types.hpp"
#include "apfc/model/rbd/chain_kinematics.hpp"
#include "apfc/model/rbd/spatial.hpp"

namespace apfc::rbd {

enum class JointType { Revolute, Prismatic };

// One actuated joint and the fixed placement in front of it. Units: rad or m, N m or N.
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  Pose placement;                                           // X_PJ: joint frame in the parent body
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();          // unit axis in the joint frame
  double lower = -std::numeric_limits<double>::infinity();  // position limit (rad or m)
  double upper = std::numeric_limits<double>::infinity();   // position limit (rad or m)
  double velocity = std::numeric_limits<double>::infinity();  // velocity limit (rad/s or m/s)
  double effort = std::numeric_limits<double>::infinity();    // effort limit (N m or N)
  double damping = 0.0;   // viscous friction coefficient (N m s/rad or N s/m), >= 0
  double friction = 0.0;  // Coulomb friction level (N m or N), >= 0
};

// Inertia of one rigid body, in the body's frame.
struct Body {
  std::string name;
  double mass = 0.0;                                  // m (kg), >= 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // c: centre of mass (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // I_C: about the centre of mass (kg m^2)
};

// The 10 inertial parameters of a body (order in the file comment; inertia about the origin).
Eigen::Matrix<double, 10, 1> inertialParameters(const Body& body);

// Body b given in frame B, expressed in frame A (X_AB the pose of B in A). Mass unchanged.
Body transformBody(const Body& b, const Pose& X_AB);

// Union of two bodies given in the same frame (a rigid weld): masses, first moments and
// inertias about the common origin add. The name is a's. Zero total mass gives a zero body.
Body mergeBodies(const Body& a, const Body& b);

// Derived per-joint constants the algorithms use (filled by Chain's constructor).
struct JointKinematics {
  JointType type = JointType::Revolute;
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();  // R_PJ
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();      // p_PJ
  Eigen::Matrix3d RK = Eigen::Matrix3d::Zero();      // R_PJ [a]x     (Rodrigues terms)
  Eigen::Matrix3d RK2 = Eigen::Matrix3d::Zero();     // R_PJ [a]x^2
  Eigen::Vector3d Ra = Eigen::Vector3d::Zero();      // R_PJ a        (prismatic offset direction)
  Motion S;  // motion subspace in the body frame: (a, 0) revolute or (0, a) prismatic
};

class Chain {
 public:
  // Validates and builds the chain. joints and bodies have the same size n >= 1; axes are
  // normalised; placement rotations must be orthonormal; masses >= 0 and finite; inertias
  // symmetric (symmetrised to round-off). Throws std::invalid_argument naming the joint or body.
  Chain(std::vector<Joint> joints, std::vector<Body> bodies, Pose tip = Pose(),
        std::string base_name = "base", std::string tip_name = "tip");

  // Number of joints n (= number of bodies).
  int nq() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  const std::vector<Body>& bodies() const { return bodies_; }
  const Body& body(int i) const { return bodies_[static_cast<std::size_t>(i)]; }
  // Pose of the tip frame in the last body's frame.
  const Pose& tipOffset() const { return tip_; }
  const std::string& baseName() const { return base_name_; }
  const std::string& tipName() const { return tip_name_; }
  // Full inertial parameter vector pi (10 n) of the bodies, order and frames in the file comment.
  const Vector& inertialParameters() const { return pi_; }
  // Derived joint constants (placement, Rodrigues terms, motion subspace) for the algorithms.
  const JointKinematics& kinematics(int i) const { return kin_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<Joint> joints_;
  std::vector<Body> bodies_;
  std::vector<JointKinematics> kin_;
  Pose tip_;
  std::string base_name_;
  std::string tip_name_;
  Vector pi_;
};

// Workspace of the chain algorithms, sized once for a Chain. Every algorithm fills what it needs;
// the fields below hold the last call's intermediate results (shapes in the comments). What
// depends on q alone (X, oX, oXtip, Sx and the tip Jacobian) lives in kin, the per-sample
// kinematics cache (chain_kinematics.hpp), keyed on its q and shared by the ChainData built in one
// ChainKinematicsSharing scope; X, oX, oXtip and Sx name its entries.
struct ChainData {
  explicit ChainData(const Chain& model);

  std::shared_ptr<ChainKinematics> kin;  // the q-only kinematics (shared within a scope)
  std::vector<Pose>& X;                  // kin->X: pose of body i in body i-1 at q (n)
  std::vector<Pose>& oX;                 // kin->oX: pose of body i in the base frame (n)
  Pose& oXtip;                           // kin->oXtip: pose of the tip frame in the base frame
  std::vector<Motion>& Sx;               // kin->Sx: axis of joint j in body i at i n + j (n^2)
  std::vector<Motion> v;                 // body velocities J_i qd, body coordinates (n)
  std::vector<Motion> w;                 // reference velocities J_i qr_d, body coordinates (n)
  std::vector<Motion> a;                 // body accelerations, body coordinates (n)
  std::vector<Force> f;                  // body forces (n)
  std::vector<Force> h;                  // body momenta I_i v_i (n)
  std::vector<Inertia> inertia;          // body spatial inertias for the current parameters (n)
  Vector zero;  // zeros (n), stands in for a vanishing velocity or acceleration
};

}  // namespace apfc::rbd

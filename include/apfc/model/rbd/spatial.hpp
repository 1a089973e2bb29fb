// Spatial (6D) vector algebra in split 3D form, after Featherstone, "Rigid Body Dynamics
// Algorithms" (2008), chapter 2.
//
// A motion vector (angular w, linear v) and a force vector (moment n, force f) are kept as pairs
// of Eigen::Vector3d in the coordinates of one body frame; v is the velocity of the body-fixed
// point at the frame origin and n the moment about that origin. Working with 3D pairs instead of
// 6x6 matrices keeps every operation to the few multiplications it needs (Featherstone 2008,
// ch. 2).
//
// A Pose (R, p) of frame B in frame A maps coordinates x_A = R x_B + p. As a spatial transform
// from A to B it acts on motion vectors as
//   w_B = R^T w_A,   v_B = R^T (v_A + w_A x p)                (Plucker transform, inverse)
// and its transpose carries force vectors from B back to A:
//   f_A = R f_B,     n_A = R n_B + p x (R f_B).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apfc::rbd {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// Pose of frame B in frame A: x_A = R x_B + p. R (3 x 3) rotation, p (3) origin of B in A.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// Motion vector: angular velocity w and linear velocity v of the point at
// the frame origin (or the accelerations thereof), both in the frame's coordinates.
struct Motion {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

// Force vector: moment n about the frame origin and force f.
struct Force {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
};

// Spatial inertia about the frame origin in its 10 inertial parameters:
// mass m, first mass moment h = m c (c the centre of mass), rotational inertia I about the origin.
struct Inertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
};

// Skew-symmetric matrix [a]x with [a]x b = a x b.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

// Motion vector m given in A expressed in B, where X is the pose of B in A (see file comment).
inline Motion toChild(const Pose& X, const Motion& m) {
  Motion out;
  out.w.noalias() = X.R.transpose() * m.w;
  out.v.noalias() = X.R.transpose() * (m.v + m.w.cross(X.p));
  return out;
}

// Force vector f given in B expressed in A, where X is the pose of B in A (transpose of toChild).
inline Force toParent(const Pose& X, const Force& f) {
  Force out;
  out.f.noalias() = X.R * f.f;
  out.n.noalias() = X.R * f.n;
  out.n += X.p.cross(out.f);
  return out;
}

// Spatial inertia given about B's origin in B's axes, expressed about A's origin in A's axes
// (the X^* I X^-1 rule of Featherstone 2008, ch. 2, in 10-parameter form):
//   h_A = R h + m p,   I_A = R I R^T + m(|p|^2 1 - p p^T) - (u p^T + p u^T) + 2 (p.u) 1,  u = R h.
inline Inertia toParent(const Pose& X, const Inertia& in) {
  Inertia out;
  out.m = in.m;
  const Eigen::Vector3d u = X.R * in.h;
  out.h = u + in.m * X.p;
  Eigen::Matrix3d RI;
  RI.noalias() = X.R * in.I;
  out.I.noalias() = RI * X.R.transpose();
  out.I.noalias() -= in.m * X.p * X.p.transpose();
  out.I.noalias() -= u * X.p.transpose() + X.p * u.transpose();
  out.I.diagonal().array() += in.m * X.p.squaredNorm() + 2.0 * X.p.dot(u);
  return out;
}

// Sum of two spatial inertias about the same origin.
inline Inertia operator+(const Inertia& a, const Inertia& b) {
  Inertia out;
  out.m = a.m + b.m;
  out.h = a.h + b.h;
  out.I = a.I + b.I;
  return out;
}

// Momentum I m of a spatial inertia times a motion vector:
//   n = I w + h x v,   f = m v + w x h.
inline Force operator*(const Inertia& in, const Motion& m) {
  Force out;
  out.n.noalias() = in.I * m.w;
  out.n += in.h.cross(m.v);
  out.f = in.m * m.v + m.w.cross(in.h);
  return out;
}

inline Motion operator+(const Motion& a, const Motion& b) { return {a.w + b.w, a.v + b.v}; }
inline Motion operator*(const Motion& a, double s) { return {a.w * s, a.v * s}; }
inline Force operator+(const Force& a, const Force& b) { return {a.n + b.n, a.f + b.f}; }
inline Force operator*(const Force& a, double s) { return {a.n * s, a.f * s}; }

// Spatial cross product of motion vectors a x b.
inline Motion cross(const Motion& a, const Motion& b) {
  return {a.w.cross(b.w), a.w.cross(b.v) + a.v.cross(b.w)};
}

// Spatial cross product of a motion and a force vector a x* f (the dual of a x).
inline Force crossStar(const Motion& a, const Force& f) {
  return {a.w.cross(f.n) + a.v.cross(f.f), a.w.cross(f.f)};
}

// Scalar product m . f of a motion and a force vector (power).
inline double dot(const Motion& m, const Force& f) { return m.w.dot(f.n) + m.v.dot(f.f); }

// Spatial inertia from 10 parameters [m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]
// (inertia about the frame origin). No physical consistency is required: estimates may be any.
template <typename Derived>
inline Inertia inertiaFromParameters(const Eigen::MatrixBase<Derived>& pi) {
  Inertia out;
  out.m = pi(0);
  out.h << pi(1), pi(2), pi(3);
  out.I << pi(4), pi(5), pi(6), pi(5), pi(7), pi(8), pi(6), pi(8), pi(9);
  return out;
}

}  // namespace apfc::rbd

#include "apfc/model/rbd/kinematics.hpp"

#include <cassert>
#include <cmath>
#include <cstring>

namespace apfc::rbd {

void updateJointPlacements(const Chain& model, ChainData& data, const VectorCRef& q) {
  assert(q.size() == model.nq());
  const int n = model.nq();
  // the placements of the same q (bitwise) are kept in the shared cache: the kernels called at one
  // q (the mass matrix, the bias, the regressors and the constraints' poses of one sample) share
  // one evaluation of the sines and cosines (chain_kinematics.hpp)
  ChainKinematics& kin = *data.kin;
  const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(double);
  if (kin.X_valid && std::memcmp(q.data(), kin.q.data(), bytes) == 0) return;
  for (int i = 0; i < n; ++i) {
    const JointKinematics& k = model.kinematics(i);
    Pose& X = kin.X[static_cast<std::size_t>(i)];
    if (k.type == JointType::Revolute) {
      // R_PJ Rot(a, q) = R_PJ + sin q R_PJ [a]x + (1 - cos q) R_PJ [a]x^2
      const double s = std::sin(q(i));
      const double c = std::cos(q(i));
      X.R = k.R0 + s * k.RK + (1.0 - c) * k.RK2;
      X.p = k.p0;
    } else {
      X.R = k.R0;
      X.p = k.p0 + q(i) * k.Ra;
    }
  }
  kin.q = q;
  kin.X_valid = true;
  // what was derived from the previous placements is stale
  kin.poses_valid = false;
  kin.Sx_valid = false;
  kin.J_valid = false;
}

void updateSubspacesInBodies(const Chain& model, ChainData& data) {
  ChainKinematics& kin = *data.kin;
  if (kin.Sx_valid) return;
  const int n = model.nq();
  for (int i = 0; i < n; ++i) {
    const std::size_t row = static_cast<std::size_t>(i * n);
    const Pose& X = kin.X[static_cast<std::size_t>(i)];
    // axes of the earlier joints carried one body further, then joint i's own axis
    for (int j = 0; j < i; ++j) {
      kin.Sx[row + static_cast<std::size_t>(j)] =
          toChild(X, kin.Sx[row - static_cast<std::size_t>(n) + static_cast<std::size_t>(j)]);
    }
    kin.Sx[row + static_cast<std::size_t>(i)] = model.kinematics(i).S;
  }
  kin.Sx_valid = true;
}

const Pose& forwardKinematics(const Chain& model, ChainData& data, const VectorCRef& q) {
  updateJointPlacements(model, data, q);
  ChainKinematics& kin = *data.kin;
  if (kin.poses_valid) return kin.oXtip;
  const int n = model.nq();
  // compose the placements outward from the base
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Pose& X = kin.X[ui];
    Pose& oX = kin.oX[ui];
    if (i == 0) {
      oX = X;
    } else {
      const Pose& parent = kin.oX[ui - 1];
      oX.R.noalias() = parent.R * X.R;
      oX.p.noalias() = parent.R * X.p;
      oX.p += parent.p;
    }
  }
  const Pose& last = kin.oX[static_cast<std::size_t>(n - 1)];
  kin.oXtip.R.noalias() = last.R * model.tipOffset().R;
  kin.oXtip.p.noalias() = last.R * model.tipOffset().p;
  kin.oXtip.p += last.p;
  kin.poses_valid = true;
  return kin.oXtip;
}

const Matrix& cachedTipJacobian(const Chain& model, ChainData& data, const VectorCRef& q) {
  forwardKinematics(model, data, q);
  ChainKinematics& kin = *data.kin;
  if (!kin.J_valid) tipJacobianAtPoses(model, data, kin.J6);
  kin.J_valid = true;
  return kin.J6;
}

void tipJacobian(const Chain& model, ChainData& data, const VectorCRef& q, MatrixRef J) {
  forwardKinematics(model, data, q);
  tipJacobianAtPoses(model, data, J);
}

void tipJacobianAtPoses(const Chain& model, const ChainData& data, MatrixRef J) {
  assert(J.rows() == 6 && J.cols() == model.nq());
  const Eigen::Vector3d& p_tip = data.oXtip.p;
  for (int j = 0; j < model.nq(); ++j) {
    const Pose& oX = data.oX[static_cast<std::size_t>(j)];
    const JointKinematics& k = model.kinematics(j);
    if (k.type == JointType::Revolute) {
      const Eigen::Vector3d z = oX.R * k.S.w;
      J.col(j).head<3>() = z.cross(p_tip - oX.p);
      J.col(j).tail<3>() = z;
    } else {
      J.col(j).head<3>().noalias() = oX.R * k.S.v;
      J.col(j).tail<3>().setZero();
    }
  }
}

void tipJdotQd(const Chain& model, ChainData& data, const VectorCRef& q, const VectorCRef& qd,
               VectorRef out) {
  forwardKinematics(model, data, q);
  tipJdotQdAtPoses(model, data, qd, out);
}

void tipJdotQdAtPoses(const Chain& model, ChainData& data, const VectorCRef& qd, VectorRef out) {
  assert(qd.size() == model.nq() && out.size() == 6);
  const int n = model.nq();
  // body velocities and bias accelerations (qdd = 0, no gravity), body coordinates
  Motion v_parent;
  Motion a_parent;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Motion vJ = model.kinematics(i).S * qd(i);
    data.v[ui] = toChild(data.X[ui], v_parent) + vJ;
    data.a[ui] = toChild(data.X[ui], a_parent) + cross(data.v[ui], vJ);
    v_parent = data.v[ui];
    a_parent = data.a[ui];
  }
  // shift to the body-fixed tip point r, then classical acceleration a_v + alpha x r + w x v_r
  const Eigen::Vector3d& r = model.tipOffset().p;
  const Eigen::Vector3d v_r = v_parent.v + v_parent.w.cross(r);
  const Eigen::Vector3d acc = a_parent.v + a_parent.w.cross(r) + v_parent.w.cross(v_r);
  const Eigen::Matrix3d& oR = data.oX[static_cast<std::size_t>(n - 1)].R;
  out.head<3>().noalias() = oR * acc;
  out.tail<3>().noalias() = oR * a_parent.w;
}

}  // namespace apfc::rbd

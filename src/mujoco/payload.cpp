#include "apfc/mujoco/payload.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <stdexcept>

#include "apfc/mujoco/mujoco_plant.hpp"

namespace apfc {
namespace {

Eigen::Quaterniond quat(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

}  // namespace

void addPayload(mjModel* m, mjData* d, const std::string& tool_geom, const Payload& payload) {
  validatePayload(payload);
  const int g = mj_name2id(m, mjOBJ_GEOM, tool_geom.c_str());
  if (g < 0) throw std::invalid_argument("addPayload: no geom named '" + tool_geom + "'");
  if (payload.mass == 0.0) return;
  const int b = m->geom_bodyid[g];
  // the payload in the body frame: X_BG from geom_pos, geom_quat
  const Eigen::Matrix3d R_BG = quat(m->geom_quat + 4 * g).normalized().toRotationMatrix();
  const Eigen::Vector3d p_BG(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
  const Eigen::Vector3d c_p = p_BG + R_BG * payload.com;
  const Eigen::Matrix3d I_p = R_BG * payload.inertia * R_BG.transpose();
  // the body's own inertia about its centre of mass, in the body frame
  const double m_b = m->body_mass[b];
  const Eigen::Vector3d c_b(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]);
  const Eigen::Matrix3d R_b = quat(m->body_iquat + 4 * b).normalized().toRotationMatrix();
  const Eigen::Vector3d d_b(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                            m->body_inertia[3 * b + 2]);
  const Eigen::Matrix3d I_b = R_b * d_b.asDiagonal() * R_b.transpose();
  // combined mass, centre and inertia about it (parallel axes)
  const double mass = m_b + payload.mass;
  const Eigen::Vector3d c = (m_b * c_b + payload.mass * c_p) / mass;
  auto shift = [&](double mi, const Eigen::Vector3d& ci) {
    const Eigen::Vector3d r = ci - c;
    return Eigen::Matrix3d(mi *
                           (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  Eigen::Matrix3d I = I_b + shift(m_b, c_b) + I_p + shift(payload.mass, c_p);
  I = 0.5 * (I + I.transpose());
  // principal axes: I = Q diag(ev) Q^T with det Q = +1
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  Eigen::Matrix3d Q = es.eigenvectors();
  if (Q.determinant() < 0.0) Q.col(2) = -Q.col(2);
  const Eigen::Quaterniond qi(Q);
  m->body_mass[b] = mass;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * b + k] = c[k];
    m->body_inertia[3 * b + k] = es.eigenvalues()[k];
  }
  m->body_iquat[4 * b] = qi.w();
  m->body_iquat[4 * b + 1] = qi.x();
  m->body_iquat[4 * b + 2] = qi.y();
  m->body_iquat[4 * b + 3] = qi.z();
  mj_setConst(m, d);
}

void addPayload(MujocoPlant& plant, const Payload& payload) {
  // the plant exposes its model read-only; changing inertial values keeps every size
  addPayload(const_cast<mjModel*>(plant.model()), plant.data(), plant.options().tool_geom, payload);
}

}  // namespace apfc

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apfc/mujoco/mujoco_plant.hpp"
#include "mujoco_detail.hpp"

namespace apfc {

using namespace mujoco_detail;

Status MujocoPlant::fail(Status s, const char* format, double a, double b) noexcept {
  std::snprintf(error_.data(), error_.size(), format, a, b);
  return s;
}

const char* MujocoPlant::newFatalWarning() noexcept {
  const mjData* d = d_.get();
  const char* what = nullptr;
  for (size_t k = 0; k < warnings_.size(); ++k) {
    const int count = d->warning[kFatalWarnings[k]].number;
    if (count != warnings_[k] && what == nullptr) what = kFatalWarningText[k];
    warnings_[k] = count;
  }
  return what;
}

int MujocoPlant::stepsPerPeriod(double period) const {
  const long k = stepsIn(period, m_->opt.timestep);
  if (k < 1)
    throw std::invalid_argument("MujocoPlant: the control period " + fmt(period) +
                                " s is not a multiple of the MuJoCo timestep " +
                                fmt(m_->opt.timestep) + " s (mujoco.timestep)");
  return static_cast<int>(k);
}

double MujocoPlant::timestep() const { return m_->opt.timestep; }

void MujocoPlant::applyTorque(const VectorCRef& tau) noexcept {
  mjData* d = d_.get();
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (act_[k] >= 0)
      d->ctrl[act_[k]] = tau[i] * act_scale_[k];
    else
      d->qfrc_applied[vadr_[k]] = tau[i];
  }
}

void MujocoPlant::readState() noexcept {
  const mjData* d = d_.get();
  for (int i = 0; i < n_; ++i) {
    q_[i] = d->qpos[qadr_[static_cast<size_t>(i)]];
    qd_[i] = d->qvel[vadr_[static_cast<size_t>(i)]];
  }
}

bool MujocoPlant::toolTableContact(const mjContact_& c) const noexcept {
  // an active contact between the tool and the table geoms, in either order
  const bool ours = (c.geom1 == tool_geom_ && c.geom2 == table_geom_) ||
                    (c.geom1 == table_geom_ && c.geom2 == tool_geom_);
  return ours && c.exclude == 0 && c.efc_address >= 0;
}

void MujocoPlant::scanContacts() noexcept {
  const mjData* d = d_.get();
  in_contact_ = false;
  penetration_ = 0.0;
  if (bilateral()) return;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (!toolTableContact(c)) continue;
    in_contact_ = true;
    penetration_ = std::max(penetration_, -c.dist);
  }
}

double MujocoPlant::normalForce() const noexcept {
  const mjModel* m = m_.get();
  const mjData* d = d_.get();
  if (!bilateral()) {
    // sum of the normal components over the tool-table contacts (contact frame: normal first)
    double f = 0.0;
    mjtNum res[6];
    for (int i = 0; i < d->ncon; ++i) {
      if (!toolTableContact(d->contact[i])) continue;
      mj_contactForce(m, d, i, res);
      f += res[0];
    }
    return f;
  }
  // the connect's three rows (world x, y, z of point1 - point2): force +f on body1, -f on body2
  for (int i = 0; i + 2 < d->nefc; ++i)
    if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == eq_id_) {
      const Eigen::Vector3d f_tool = eq_sign_ * vec3(d->efc_force + i);
      return -f_tool.dot(opt_.normal);
    }
  return 0.0;
}

void MujocoPlant::solveFollower(const Eigen::Vector3d& residual) noexcept {
  // least-squares step of the follower's joints: (Jf^T Jf + 1e-14 I) delta = -Jf^T residual, in
  // the workspace sized at construction (no allocation)
  normal_.noalias() = jfree_.transpose() * jfree_;
  normal_.diagonal().array() += 1e-14;
  normal_ldlt_.compute(normal_);
  grad_.noalias() = jfree_.transpose() * residual;
  delta_ = normal_ldlt_.solve(grad_);
  delta_ = -delta_;
}

Status MujocoPlant::placeFollower() noexcept {
  // Gauss-Newton on the connect residual r = p1 - p2 over the follower's joints, then its
  // velocity so that the connect's rate vanishes: the tool's motion in the plane is followed
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  const mjtNum* data = m->eq_data + mjNEQDATA * eq_id_;
  const int b1 = m->eq_obj1id[eq_id_], b2 = m->eq_obj2id[eq_id_];
  const int nf = static_cast<int>(free_vadr_.size());
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int it = 0; it < 20; ++it) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const Eigen::Vector3d p1 = vec3(d->xpos + 3 * b1) + mat3(d->xmat + 9 * b1) * vec3(data);
    const Eigen::Vector3d p2 = vec3(d->xpos + 3 * b2) + mat3(d->xmat + 9 * b2) * vec3(data + 3);
    r = p1 - p2;
    mj_jac(m, d, jac1_.data(), nullptr, p1.data(), b1);
    mj_jac(m, d, jac2_.data(), nullptr, p2.data(), b2);
    for (int k = 0; k < nf; ++k)
      for (int row = 0; row < 3; ++row)
        jfree_(row, k) =
            jac1_[static_cast<size_t>(row * m->nv + free_vadr_[static_cast<size_t>(k)])] -
            jac2_[static_cast<size_t>(row * m->nv + free_vadr_[static_cast<size_t>(k)])];
    grad_.noalias() = jfree_.transpose() * r;
    if (it > 0 && grad_.norm() < 1e-15) break;
    solveFollower(r);
    for (int k = 0; k < nf; ++k) d->qpos[free_qadr_[static_cast<size_t>(k)]] += delta_[k];
  }
  if (!(r.norm() <= opt_.bilateral_tolerance))
    return fail(Status::ProjectionFailed,
                "bilateral: the tool is %.3g m off the plane at reset (tolerance %.3g m): start "
                "on the constraint, or move the plane with table_shift",
                r.norm(), opt_.bilateral_tolerance);
  // connect rate J qvel = 0 with the controlled joints' velocity given
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int row = 0; row < 3; ++row)
    for (int k = 0; k < m->nv; ++k)
      v[row] += (jac1_[static_cast<size_t>(row * m->nv + k)] -
                 jac2_[static_cast<size_t>(row * m->nv + k)]) *
                d->qvel[k];
  solveFollower(v);
  for (int k = 0; k < nf; ++k) d->qvel[free_vadr_[static_cast<size_t>(k)]] += delta_[k];
  return Status::Ok;
}

Status MujocoPlant::reset(double t0, const Vector& q0, const Vector& qd0) {
  // no exceptions; trouble as a Status with lastError()
  error_[0] = '\0';
  if (q0.size() != n_ || qd0.size() != n_)
    return fail(Status::NonFinite, "reset: expected q0 and qd0 of size %.0f", n_);
  if (!q0.allFinite() || !qd0.allFinite() || !std::isfinite(t0))
    return fail(Status::NonFinite, "reset: non-finite initial state");
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  mj_resetData(m, d);
  d->time = t0;
  for (int i = 0; i < n_; ++i) {
    d->qpos[qadr_[static_cast<size_t>(i)]] = q0[i];
    d->qvel[vadr_[static_cast<size_t>(i)]] = qd0[i];
  }
  Status s = Status::Ok;
  if (bilateral()) s = placeFollower();
  mj_forward(m, d);
  readState();
  scanContacts();
  t_ = t0;
  steps_ = 0;
  last_dt_ = -1.0;
  last_nsub_ = 0;
  no_contact_time_ = 0.0;
  losses_ = 0;
  contact_at_reset_ = in_contact_;
  stepped_contact_ = in_contact_;
  first_contact_ = -1.0;
  newFatalWarning();
  return s;
}

void MujocoPlant::noteContactChange(double t) noexcept {
  // against the state of the previous step (multipliers() rescans contacts for logging, so
  // in_contact_ itself is not the previous step's)
  const bool was = stepped_contact_;
  stepped_contact_ = in_contact_;
  if (was == in_contact_) return;
  if (!in_contact_) {
    // contact lost: a new event
    if (losses_ < kMaxContactEvents) events_[static_cast<size_t>(losses_)] = ContactLoss{t, -1.0};
    ++losses_;
  } else if (losses_ > 0) {
    // regained after a loss
    if (losses_ <= kMaxContactEvents) events_[static_cast<size_t>(losses_ - 1)].regained_at = t;
  } else if (first_contact_ < 0.0) {
    // the first contact of a run that started without one
    first_contact_ = t;
  }
}

Status MujocoPlant::advance(double dt, const VectorCRef& tau) {
  // real-time safe: no allocation, no exceptions, no I/O (MuJoCo prints its own warnings)
  error_[0] = '\0';
  if (tau.size() != n_ || !tau.allFinite())
    return fail(Status::NonFinite, "advance: torque of wrong size or not finite");
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  const double h = m->opt.timestep;
  if (dt != last_dt_) {
    const long k = stepsIn(dt, h);
    if (k < 1)
      return fail(Status::StepTooSmall,
                  "advance: the period %.9g s is not a multiple of the MuJoCo timestep %.9g s", dt,
                  h);
    last_dt_ = dt;
    last_nsub_ = static_cast<int>(k);
  }
  applyTorque(tau);
  for (int k = 0; k < last_nsub_; ++k) {
    mj_step(m, d);
    ++steps_;
    // MuJoCo's bad numbers or full buffers end the run
    if (const char* what = newFatalWarning()) {
      readState();
      std::snprintf(error_.data(), error_.size(), "MuJoCo at t = %.6f s: %s", d->time, what);
      return Status::NonFinite;
    }
    // the contact-loss policy: no tool-table contact for longer than the timeout
    if (!bilateral()) {
      scanContacts();
      noteContactChange(d->time);
      no_contact_time_ = in_contact_ ? 0.0 : no_contact_time_ + h;
      if (no_contact_time_ > opt_.contact_loss_timeout) {
        readState();
        return fail(Status::Diverged,
                    "no contact between the tool and the table for %.3g s (at t = %.6f s): the "
                    "tool left the table or never reached it",
                    no_contact_time_, d->time);
      }
    }
  }
  readState();
  t_ += dt;
  return Status::Ok;
}

Status MujocoPlant::multipliers(const VectorCRef& tau, VectorRef lambda) {
  // real-time safe; the forward pass at the current state leaves the trajectory unchanged (the
  // solver's warm start is kept)
  error_[0] = '\0';
  if (tau.size() != n_ || lambda.size() != 1 || !tau.allFinite())
    return fail(Status::NonFinite, "multipliers: wrong sizes or non-finite torque");
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  for (int k = 0; k < m->nv; ++k) warm_[k] = d->qacc_warmstart[k];
  applyTorque(tau);
  mj_forward(m, d);
  for (int k = 0; k < m->nv; ++k) d->qacc_warmstart[k] = warm_[k];
  scanContacts();
  lambda[0] = normalForce();
  if (!std::isfinite(lambda[0])) return fail(Status::NonFinite, "multipliers: non-finite force");
  return Status::Ok;
}

double MujocoPlant::constraintResidual() {
  if (constraint_ == nullptr) return 0.0;
  constraint_->phi(q_, *cdata_, phi_);
  return phi_.cwiseAbs().maxCoeff();
}

}  // namespace apfc

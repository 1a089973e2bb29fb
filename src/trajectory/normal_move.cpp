#include "apfc/trajectory/normal_move.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace apfc {

NormalMove::NormalMove(PointKinematics& kinematics, const Vector& direction,
                       const NormalMoveParams& params)
    : kin_(kinematics), p_(params), n_(kinematics.nq()), m_(kinematics.dim()), llt_(m_) {
  if (direction.size() != m_ || !(direction.norm() > 0.0) || !direction.allFinite())
    throw std::invalid_argument(
        "NormalMove: direction: expected a non-zero vector of the tool "
        "point's dimension");
  if (!(p_.speed > 0.0) || !(p_.distance >= 0.0) || !(p_.accel_time > 0.0) ||
      !(p_.stop_time > 0.0) || !(p_.k_p >= 0.0) || !(p_.k_null >= 0.0) || !(p_.mu >= 0.0))
    throw std::invalid_argument(
        "NormalMove: expected speed > 0, distance >= 0, accel_time, stop_time > 0, k_p, k_null, mu "
        ">= 0");
  nu_ = direction.normalized();
  q0_.setZero(n_);
  q_.setZero(n_);
  qd_.setZero(n_);
  qd_prev_.setZero(n_);
  dq_.setZero(n_);
  p0_.setZero(m_);
  p_now_.setZero(m_);
  pd_.setZero(m_);
  e_.setZero(m_);
  w_.setZero(m_);
  J_.setZero(m_, n_);
  A_.setZero(m_, m_);
}

double NormalMove::duration() const {
  return p_.distance > 0.0 ? p_.distance / p_.speed + 0.5 * (p_.accel_time + p_.stop_time)
                           : std::numeric_limits<double>::infinity();
}

void NormalMove::start(const VectorCRef& q_start) noexcept {
  q0_ = q_start;
  q_ = q_start;
  qd_.setZero();
  qd_prev_.setZero();
  kin_.position(q_, p0_);
  tau_ = 0.0;
  s_ = 0.0;
}

Status NormalMove::step(double h, Reference& ref) noexcept {
  // real-time safe: the path's arc length and speed at the end of this sample
  tau_ += h;
  double sd = 0.0;
  const double Ta = p_.accel_time, Ts = p_.stop_time, v = p_.speed;
  // smooth start over T_a: s = v/2 (x - T_a/pi sin(pi x / T_a)), s_dot = v (1 - cos(pi x / T_a))/2
  auto rise = [v](double x, double& s, double& s_dot, double T) {
    s = 0.5 * v * (x - T / M_PI * std::sin(M_PI * x / T));
    s_dot = 0.5 * v * (1.0 - std::cos(M_PI * x / T));
  };
  if (p_.distance > 0.0) {
    // retract: rise, cruise at v, the mirrored rise over T_s down to rest at s = d
    const double T = duration();
    if (tau_ < Ta) {
      rise(tau_, s_, sd, Ta);
    } else if (tau_ < T - Ts) {
      s_ = v * (tau_ - 0.5 * Ta);
      sd = v;
    } else {
      double sm = 0.0;
      rise(std::max(0.0, T - tau_), sm, sd, Ts);
      s_ = p_.distance - sm;
    }
  } else {
    if (tau_ < Ta) {
      rise(tau_, s_, sd, Ta);
    } else {
      s_ = p_.speed * (tau_ - 0.5 * Ta);
      sd = p_.speed;
    }
  }
  // qd_d = J^+ (p_d_dot + k_p (p_d - p(q_d))) + (I - J^+ J) k_null (q_start - q_d)
  kin_.position(q_, p_now_);
  kin_.jacobian(q_, J_);
  e_ = p0_ + s_ * nu_ - p_now_;
  pd_ = sd * nu_ + p_.k_p * e_;
  A_.noalias() = J_ * J_.transpose();
  A_.diagonal().array() += p_.mu * p_.mu;
  llt_.compute(A_);
  if (llt_.info() != Eigen::Success) return Status::SingularConstraint;
  dq_ = p_.k_null * (q0_ - q_);
  w_.noalias() = J_ * dq_;
  pd_ -= w_;
  w_ = llt_.solve(pd_);
  qd_prev_ = qd_;
  qd_ = dq_;
  qd_.noalias() += J_.transpose() * w_;
  q_ += h * qd_;
  ref.q = q_;
  ref.qd = qd_;
  ref.qdd = (qd_ - qd_prev_) / h;
  return q_.allFinite() ? Status::Ok : Status::NonFinite;
}

}  // namespace apfc

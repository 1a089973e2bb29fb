// A straight-line move of the tool point along a fixed direction at a set speed, as a joint
// reference for free-space control: the guarded approach towards a surface (no end: it runs until
// the task stops it) and the retract away from it (a set distance, then at rest).
//
// Tool path, from p0 = p(q_start) along the unit direction nu (m):
//   approach: s_dot = v (1 - cos(pi tau / T_a)) / 2 for tau < T_a, then v     (smooth start)
//   retract:  the same start, v, then the mirrored stop over T_s ending at s = d at
//             T = d / v + (T_a + T_s) / 2 (needs d >= v (T_a + T_s) / 2), then at rest
//   p_d(tau) = p0 + s(tau) nu
// Joint reference by differential inverse kinematics, integrated at the sample period h:
//   qd_d = J^+ (p_d_dot + k_p (p_d - p(q_d))) + (I - J^+ J) k_null (q_start - q_d)
//   J^+ = J^T (J J^T + mu^2 I)^-1,   q_d += h qd_d,   qdd_d = (qd_d - qd_d,prev) / h
// J = dp/dq (m x n) of the PointKinematics. start() allocates nothing; step() is real-time safe.
#pragma once

#include <Eigen/Cholesky>

#include "apfc/trajectory/reference.hpp"
#include "apfc/trajectory/task_space_reference.hpp"

namespace apfc {

struct NormalMoveParams {
  double speed = 0.02;      // v [m/s], > 0
  double distance = 0.0;    // d [m]: > 0 a retract of that length, 0 an open-ended approach
  double accel_time = 0.1;  // T_a of the smooth start [s], > 0
  double stop_time = 0.1;   // T_s of the retract's smooth stop [s], > 0
  double k_p = 50.0;        // task-space position feedback of the IK [1/s], >= 0
  double k_null = 5.0;      // null-space pull to q_start [1/s], >= 0
  double mu = 1e-3;         // damping of the least squares [m]
};

class NormalMove {
 public:
  // kinematics must outlive the move. direction: nu (m), normalised here. Throws
  // std::invalid_argument on bad sizes or parameters.
  NormalMove(PointKinematics& kinematics, const Vector& direction, const NormalMoveParams& params);

  // Changes the speed and distance (values as in NormalMoveParams, not checked). Real-time safe.
  void setProfile(double speed, double distance) noexcept {
    p_.speed = speed;
    p_.distance = distance;
  }
  // Starts at q_start at rest. Real-time safe.
  void start(const VectorCRef& q_start) noexcept;
  // Advances by one sample h and writes q_d, qd_d, qdd_d into ref. Real-time safe.
  Status step(double h, Reference& ref) noexcept;

  double elapsed() const { return tau_; }
  // Arc length s travelled so far [m].
  double travelled() const { return s_; }
  // True for a retract that has covered its distance.
  bool finished() const { return p_.distance > 0.0 && tau_ >= duration(); }
  // Retract: d / v + (T_a + T_s) / 2; approach: infinity.
  double duration() const;

 private:
  PointKinematics& kin_;
  NormalMoveParams p_;
  int n_, m_;
  Vector nu_, q0_, q_, qd_, qd_prev_, p0_, p_now_, pd_, e_, w_, dq_;
  Matrix J_, A_;
  Eigen::LLT<Matrix> llt_;
  double tau_ = 0.0, s_ = 0.0;
};

}  // namespace apfc

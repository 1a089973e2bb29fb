// The observability floor of the sensorless force estimate (issue 11, item 6;
// docs/force-observability.md): the force error left by the part of the initial parameter error
// that the task's motion cannot identify within its duration.
//
// Along the reference (samples k at spacing dt) the tangent-space regressor Y_t = N Y,
//   N = I - J^T (J J^T)^-1 J,    Y = Y(q_d, qd_d, qd_d, qdd_d)   (n x l),
// is the only channel through which a parameter error theta_tilde is seen while the tool stays on
// the surface (N J^T = 0 removes every constraint force; docs/sensorless.md, sec. 4). Stacked as
// W = [sqrt(dt) N_k Y_k S]_k, with S = diag(s) the parameters' scales (|theta_j|, floored at
// 1e-6 of the largest), W^T W = S (integral Y_t^T Y_t dt) S is the composite law's Gram matrix in
// relative units. Its SVD W = U Sigma V^T gives directions v_i with signal energy sigma_i^2 per
// unit relative error. A least-squares fit over the run from tangential torques with white noise
// of standard deviation sigma_tau per sample (period T_s) has the standard deviation
// sigma_tau sqrt(T_s) / sigma_i along v_i; the direction is not identified within the run when
// that exceeds the relative error to be found, delta (the initial error's RMS relative size):
//   sigma_i < sigma_c = sigma_tau sqrt(T_s) / delta                               (the cutoff)
// (equivalently sqrt(sigma_i^2 / T_run) < sigma_tau sqrt(T_s / T_run) / delta: the run's length
// enters through the Gram's growth). The torque noise is that of the encoder's velocity through
// the filtered momentum of the prediction error:
//   sigma_tau = lambda_f max_path lambda_max(M) sigma_qd,   sigma_qd = sqrt(2) sigma_q / T_s
// (velocity by a difference of two encoder readings of noise sigma_q).
// The unidentifiable part theta_u = S V_u V_u^T S^-1 theta_tilde (V_u the directions below the
// cutoff) moves the model multiplier by (to first order; the model multiplier's sensitivity)
//   lambda_hat - lambda = -S_hat^-1 J M^-1 Y theta_u,   S_hat = J M^-1 J^T,
// and the floor is its largest norm along the path.
#pragma once

#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/tuning.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

struct ObservabilityFloorOptions {
  double encoder_noise = 1e-6;     // sigma_q [rad], >= 0
  double Ts = 1e-3;                // sample period [s], > 0
  double filter_bandwidth = 10.0;  // lambda_f of the prediction error's filter [1/s], > 0
};

struct ObservabilityFloor {
  double floor = 0.0;       // max_path |lambda shift of theta_u| [N]
  double cutoff = 0.0;      // sigma_c (relative units, N m sqrt(s))
  double sigma_tau = 0.0;   // torque noise per sample [N m]
  double delta = 0.0;       // RMS relative initial error
  int unidentified = 0;     // number of directions below the cutoff (of l)
  double error_full = 0.0;  // max_path |lambda shift of the whole theta_tilde| [N]
  Vector singular_values;   // sigma_i, descending (relative units)
};

// The floor for the model (true parameters theta, l), the constraint, the reference samples
// path (spacing dt [s], the run's duration = path.size() dt) and the initial estimate theta_hat0.
// Allocates; throws std::invalid_argument on bad input or a singular M or J J^T.
ObservabilityFloor observabilityFloor(const RobotModel& model,
                                      const HolonomicConstraint& constraint,
                                      const VectorCRef& theta, const VectorCRef& theta_hat0,
                                      const std::vector<PathSample>& path, double dt,
                                      const ObservabilityFloorOptions& options = {});

}  // namespace apfc

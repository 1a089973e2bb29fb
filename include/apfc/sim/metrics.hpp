// Summary metrics of a closed-loop run, computed from its log (column names as in simulation.hpp).
#pragma once

#include <vector>

#include "apfc/sim/log.hpp"

namespace apfc {

struct RunMetrics {
  double max_pos_err_last_quarter = 0;  // max_i |q_i - q_d,i| over the last quarter [rad]
  double max_vel_err_last_quarter = 0;  // max_i |dq_i - dq_d,i| over the last quarter [rad/s]
  double rms_xb1 = 0;                   // RMS over the run of |q - q_d| (2-norm) [rad]
  double max_force_err_after_1s = 0;    // max_k |lambda_k - lambda_d,k|, t >= t0 + 1 s [N]
  double max_force_err_second_half = 0; // same over the second half [N]
  double rms_force_err_second_half = 0; // RMS of |lambda - lambda_d| over the second half [N]
  double max_est_err_after_1s = 0;      // max_k |lambda_k - lambda_hat_k|, t >= t0 + 1 s [N]
  double max_est_err_second_half = 0;   // same over the second half [N]
  double rms_est_err_second_half = 0;   // RMS of |lambda - lambda_hat| over the second half [N]
  double mean_lambda_second_half = 0;   // mean of lambda_1 over the second half [N]
  double max_phi = 0;                   // max |Phi(q)| [m]
  double max_tau = 0;                   // max_i |tau_i| [N m]
  double rms_tau = 0;                   // RMS of |tau| (2-norm) [N m]
  double tau_total_variation_per_s = 0; // sum_k |tau(t_k+1) - tau(t_k)|_1 / duration [N m/s]
  std::vector<double> final_theta_hat;  // theta_hat at the end
};

// n joints, r multipliers, l parameters. The log must hold at least two rows.
RunMetrics computeMetrics(const TrajectoryLog& log, int n, int r, int l);

}  // namespace apfc

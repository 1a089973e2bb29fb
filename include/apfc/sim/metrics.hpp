// Summary metrics of a closed-loop run, computed from its log (column names as in simulation.hpp).
#pragma once

#include <vector>

#include "apfc/sim/log.hpp"

namespace apfc {

struct RunMetrics {
  double max_pos_err_last_quarter = 0;   // max_i |q_i - q_d,i| over the last quarter [rad]
  double max_vel_err_last_quarter = 0;   // max_i |dq_i - dq_d,i| over the last quarter [rad/s]
  double rms_xb1 = 0;                    // RMS over the run of |q - q_d| (2-norm) [rad]
  double max_force_err_after_1s = 0;     // max_k |lambda_k - lambda_d,k|, t >= t0 + 1 s [N]
  double max_force_err_second_half = 0;  // same over the second half [N]
  double rms_force_err_second_half = 0;  // RMS of |lambda - lambda_d| over the second half [N]
  double max_est_err_after_1s = 0;       // max_k |lambda_k - lambda_hat_k|, t >= t0 + 1 s [N]
  double max_est_err_second_half = 0;    // same over the second half [N]
  double rms_est_err_second_half = 0;    // RMS of |lambda - lambda_hat| over the second half [N]
  double mean_lambda_second_half = 0;    // mean of lambda_1 over the second half [N]
  double max_phi = 0;                    // max |Phi(q)| [m]
  double max_tau = 0;                    // max_i |tau_i| [N m]
  double rms_tau = 0;                    // RMS of |tau| (2-norm) [N m]
  double tau_total_variation_per_s = 0;  // sum_k |tau(t_k+1) - tau(t_k)|_1 / duration [N m/s]
  // After the transient, t >= t_transient; all on the 2-norm of the error vector.
  double t_transient = 0;                    // start of the "after the transient" window [s]
  double rms_pos_err_after_transient = 0;    // RMS |q - q_d| [rad]
  double max_pos_err_after_transient = 0;    // max |q - q_d| [rad]
  double rms_force_err_after_transient = 0;  // RMS |lambda - lambda_d| [N]
  double max_force_err_after_transient = 0;  // max |lambda - lambda_d| [N]
  double rms_est_err_after_transient = 0;    // RMS |lambda - lambda_hat| [N]
  double max_est_err_after_transient = 0;    // max |lambda - lambda_hat| [N]
  std::vector<double> final_theta_hat;       // theta_hat at the end
};

// The metrics accumulated row by row as a LogSink, for a run whose rows are streamed rather than
// kept: t_first and t_last are the times of the first and last rows (they place the windows),
// known before the run (lastOutputTime() in simulation.hpp). Fed the same rows, result() equals
// computeMetrics() on the kept log.
class MetricsAccumulator : public LogSink {
 public:
  MetricsAccumulator(int n, int r, int l, double t_first, double t_last, double transient = -1.0);
  void begin(const std::vector<std::string>& columns) override;
  void row(const double* v) override;
  // The metrics of the rows so far (zeros with fewer than two rows).
  RunMetrics result() const;
  long rows() const { return rows_; }
  // Where the "after the transient" metrics start [s].
  double transientStart() const { return m_.t_transient; }

 private:
  int n_, r_, l_;
  std::vector<int> cq_, cqd_, cdq_, cdqd_, ctau_, clam_, clamd_, clamh_, cth_;
  int cphi_ = -1;
  double t0_, t1_, t_quarter_, t_half_, t_1s_;
  RunMetrics m_;
  std::vector<double> tau_prev_, theta_last_;
  double sum_pt_ = 0, sum_ft_ = 0, sum_et_ = 0, sum_xb1_ = 0, sum_tau_ = 0, sum_f_ = 0, sum_e_ = 0,
         sum_lam_ = 0, tv_ = 0;
  long n_tr_ = 0, n_half_ = 0, rows_ = 0;
};

// n joints, r multipliers, l parameters. The log must hold at least two rows. transient: length
// of the transient from the log's first time [s]; < 0: half the run.
RunMetrics computeMetrics(const TrajectoryLog& log, int n, int r, int l, double transient = -1.0);

}  // namespace apfc

#include "apfc/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace apfc {

RunMetrics computeMetrics(const TrajectoryLog& log, int n, int r, int l, double transient) {
  RunMetrics m;
  const long rows = log.numRows();
  if (rows < 2) return m;
  // column indices, looked up once
  auto cols = [&](const std::string& base, int k) {
    std::vector<int> idx(static_cast<size_t>(k));
    for (int i = 0; i < k; ++i)
      idx[static_cast<size_t>(i)] = log.column(base + "_" + std::to_string(i + 1));
    return idx;
  };
  const std::vector<int> cq = cols("q", n), cqd = cols("qd", n), cdq = cols("dq", n),
                         cdqd = cols("dqd", n), ctau = cols("tau", n), clam = cols("lambda", r),
                         clamd = cols("lambda_d", r), clamh = cols("lambda_hat", r),
                         cth = cols("theta_hat", l);
  const int cphi = log.column("phi");
  const double t0 = log.at(0, 0), t1 = log.at(rows - 1, 0), dur = t1 - t0;
  const double t_quarter = t1 - 0.25 * dur, t_half = t0 + 0.5 * dur, t_1s = t0 + 1.0;
  m.t_transient = transient < 0.0 ? t_half : t0 + transient;
  double sum_pt = 0, sum_ft = 0, sum_et = 0;
  long n_tr = 0;

  double sum_xb1 = 0, sum_tau = 0, sum_f = 0, sum_e = 0, sum_lam = 0, tv = 0;
  long n_half = 0;
  for (long k = 0; k < rows; ++k) {
    const double t = log.at(k, 0);
    double xb1sq = 0, tausq = 0;
    for (int i = 0; i < n; ++i) {
      const double e = log.at(k, cq[i]) - log.at(k, cqd[i]);
      const double ev = log.at(k, cdq[i]) - log.at(k, cdqd[i]);
      const double tau = log.at(k, ctau[i]);
      xb1sq += e * e;
      tausq += tau * tau;
      m.max_tau = std::max(m.max_tau, std::abs(tau));
      if (t >= t_quarter) {
        m.max_pos_err_last_quarter = std::max(m.max_pos_err_last_quarter, std::abs(e));
        m.max_vel_err_last_quarter = std::max(m.max_vel_err_last_quarter, std::abs(ev));
      }
      if (k > 0) tv += std::abs(tau - log.at(k - 1, ctau[i]));
    }
    sum_xb1 += xb1sq;
    sum_tau += tausq;
    double fsq = 0, esq = 0;
    for (int j = 0; j < r; ++j) {
      const double lam = log.at(k, clam[j]);
      const double ef = std::abs(lam - log.at(k, clamd[j]));
      const double ee = std::abs(lam - log.at(k, clamh[j]));
      fsq += ef * ef;
      esq += ee * ee;
      if (t >= t_1s) {
        m.max_force_err_after_1s = std::max(m.max_force_err_after_1s, ef);
        m.max_est_err_after_1s = std::max(m.max_est_err_after_1s, ee);
      }
      if (t >= t_half) {
        m.max_force_err_second_half = std::max(m.max_force_err_second_half, ef);
        m.max_est_err_second_half = std::max(m.max_est_err_second_half, ee);
      }
    }
    if (t >= m.t_transient) {
      sum_pt += xb1sq;
      sum_ft += fsq;
      sum_et += esq;
      ++n_tr;
      m.max_pos_err_after_transient = std::max(m.max_pos_err_after_transient, std::sqrt(xb1sq));
      m.max_force_err_after_transient = std::max(m.max_force_err_after_transient, std::sqrt(fsq));
      m.max_est_err_after_transient = std::max(m.max_est_err_after_transient, std::sqrt(esq));
    }
    if (t >= t_half) {
      sum_f += fsq;
      sum_e += esq;
      sum_lam += r > 0 ? log.at(k, clam[0]) : 0.0;
      ++n_half;
    }
    m.max_phi = std::max(m.max_phi, std::abs(log.at(k, cphi)));
  }
  m.rms_xb1 = std::sqrt(sum_xb1 / rows);
  m.rms_tau = std::sqrt(sum_tau / rows);
  if (n_half > 0) {
    m.rms_force_err_second_half = std::sqrt(sum_f / n_half);
    m.rms_est_err_second_half = std::sqrt(sum_e / n_half);
    m.mean_lambda_second_half = sum_lam / n_half;
  }
  if (n_tr > 0) {
    m.rms_pos_err_after_transient = std::sqrt(sum_pt / n_tr);
    m.rms_force_err_after_transient = std::sqrt(sum_ft / n_tr);
    m.rms_est_err_after_transient = std::sqrt(sum_et / n_tr);
  }
  m.tau_total_variation_per_s = dur > 0 ? tv / dur : 0.0;
  for (int i = 0; i < l; ++i) m.final_theta_hat.push_back(log.at(rows - 1, cth[i]));
  return m;
}

}  // namespace apfc

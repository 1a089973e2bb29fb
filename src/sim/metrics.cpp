#include "apfc/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apfc {

MetricsAccumulator::MetricsAccumulator(int n, int r, int l, double t_first, double t_last,
                                       double transient)
    : n_(n), r_(r), l_(l), t0_(t_first), t1_(t_last) {
  const double dur = t1_ - t0_;
  t_quarter_ = t1_ - 0.25 * dur;
  t_half_ = t0_ + 0.5 * dur;
  t_1s_ = t0_ + 1.0;
  m_.t_transient = transient < 0.0 ? t_half_ : t0_ + transient;
  tau_prev_.assign(static_cast<size_t>(n), 0.0);
  theta_last_.assign(static_cast<size_t>(l), 0.0);
}

void MetricsAccumulator::begin(const std::vector<std::string>& columns) {
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    throw std::invalid_argument("metrics: no column " + name + " in the log");
  };
  auto cols = [&](const std::string& base, int k) {
    std::vector<int> idx(static_cast<size_t>(k));
    for (int i = 0; i < k; ++i)
      idx[static_cast<size_t>(i)] = column(base + "_" + std::to_string(i + 1));
    return idx;
  };
  cq_ = cols("q", n_);
  cqd_ = cols("qd", n_);
  cdq_ = cols("dq", n_);
  cdqd_ = cols("dqd", n_);
  ctau_ = cols("tau", n_);
  clam_ = cols("lambda", r_);
  clamd_ = cols("lambda_d", r_);
  clamh_ = cols("lambda_hat", r_);
  cth_ = cols("theta_hat", l_);
  cphi_ = column("phi");
}

void MetricsAccumulator::row(const double* v) {
  RunMetrics& m = m_;
  const double t = v[0];
  double xb1sq = 0, tausq = 0;
  for (int i = 0; i < n_; ++i) {
    const double e = v[cq_[i]] - v[cqd_[i]];
    const double ev = v[cdq_[i]] - v[cdqd_[i]];
    const double tau = v[ctau_[i]];
    xb1sq += e * e;
    tausq += tau * tau;
    m.max_tau = std::max(m.max_tau, std::abs(tau));
    if (t >= t_quarter_) {
      m.max_pos_err_last_quarter = std::max(m.max_pos_err_last_quarter, std::abs(e));
      m.max_vel_err_last_quarter = std::max(m.max_vel_err_last_quarter, std::abs(ev));
    }
    if (rows_ > 0) tv_ += std::abs(tau - tau_prev_[static_cast<size_t>(i)]);
    tau_prev_[static_cast<size_t>(i)] = tau;
  }
  sum_xb1_ += xb1sq;
  sum_tau_ += tausq;
  double fsq = 0, esq = 0;
  for (int j = 0; j < r_; ++j) {
    const double lam = v[clam_[j]];
    const double ef = std::abs(lam - v[clamd_[j]]);
    const double ee = std::abs(lam - v[clamh_[j]]);
    fsq += ef * ef;
    esq += ee * ee;
    if (t >= t_1s_) {
      m.max_force_err_after_1s = std::max(m.max_force_err_after_1s, ef);
      m.max_est_err_after_1s = std::max(m.max_est_err_after_1s, ee);
    }
    if (t >= t_half_) {
      m.max_force_err_second_half = std::max(m.max_force_err_second_half, ef);
      m.max_est_err_second_half = std::max(m.max_est_err_second_half, ee);
    }
  }
  if (t >= m.t_transient) {
    sum_pt_ += xb1sq;
    sum_ft_ += fsq;
    sum_et_ += esq;
    ++n_tr_;
    m.max_pos_err_after_transient = std::max(m.max_pos_err_after_transient, std::sqrt(xb1sq));
    m.max_force_err_after_transient = std::max(m.max_force_err_after_transient, std::sqrt(fsq));
    m.max_est_err_after_transient = std::max(m.max_est_err_after_transient, std::sqrt(esq));
  }
  if (t >= t_half_) {
    sum_f_ += fsq;
    sum_e_ += esq;
    sum_lam_ += r_ > 0 ? v[clam_[0]] : 0.0;
    ++n_half_;
  }
  m.max_phi = std::max(m.max_phi, std::abs(v[cphi_]));
  for (int i = 0; i < l_; ++i) theta_last_[static_cast<size_t>(i)] = v[cth_[i]];
  ++rows_;
}

RunMetrics MetricsAccumulator::result() const {
  if (rows_ < 2) return RunMetrics{};
  RunMetrics m = m_;
  m.rms_xb1 = std::sqrt(sum_xb1_ / rows_);
  m.rms_tau = std::sqrt(sum_tau_ / rows_);
  if (n_half_ > 0) {
    m.rms_force_err_second_half = std::sqrt(sum_f_ / n_half_);
    m.rms_est_err_second_half = std::sqrt(sum_e_ / n_half_);
    m.mean_lambda_second_half = sum_lam_ / n_half_;
  }
  if (n_tr_ > 0) {
    m.rms_pos_err_after_transient = std::sqrt(sum_pt_ / n_tr_);
    m.rms_force_err_after_transient = std::sqrt(sum_ft_ / n_tr_);
    m.rms_est_err_after_transient = std::sqrt(sum_et_ / n_tr_);
  }
  const double dur = t1_ - t0_;
  m.tau_total_variation_per_s = dur > 0 ? tv_ / dur : 0.0;
  m.final_theta_hat = theta_last_;
  return m;
}

RunMetrics computeMetrics(const TrajectoryLog& log, int n, int r, int l, double transient) {
  const long rows = log.numKeptRows();
  if (rows < 2) return RunMetrics{};
  MetricsAccumulator acc(n, r, l, log.at(0, 0), log.at(rows - 1, 0), transient);
  acc.begin(log.columns());
  std::vector<double> row(static_cast<size_t>(log.numColumns()));
  for (long k = 0; k < rows; ++k) {
    for (int c = 0; c < log.numColumns(); ++c) row[static_cast<size_t>(c)] = log.at(k, c);
    acc.row(row.data());
  }
  return acc.result();
}

}  // namespace apfc

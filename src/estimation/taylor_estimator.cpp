#include "apfc/estimation/taylor_estimator.hpp"

namespace apfc {

TaylorSeriesEstimator::TaylorSeriesEstimator(int r, const TaylorParams& params)
    : r_(r), prm_(params) {}

void TaylorSeriesEstimator::reset(double t0, VectorRef psi) noexcept {
  t0_ = t0;
  j_ = 0;
  psi.setZero();
}

void TaylorSeriesEstimator::startNextInterval(VectorRef psi) noexcept {
  const int p = prm_.p;
  ++j_;
  if (!prm_.continuity) {
    psi.setZero();
    return;
  }
  // re-expand each polynomial about the new t_j: a_m <- sum_{k >= m} a_k T^(k-m) / (k-m)!
  for (int i = 0; i < r_; ++i) {
    auto a = psi.segment(i * p, p);
    for (int m = 0; m < p; ++m) {
      double acc = 0.0, w = 1.0;
      for (int k = m; k < p; ++k) {
        acc += a[k] * w;
        w *= prm_.T / static_cast<double>(k - m + 1);
      }
      a[m] = acc;  // a[k] for k > m is read before it is overwritten (m increases)
    }
  }
}

void TaylorSeriesEstimator::basis(double t, VectorRef g) const noexcept {
  // eq. 4: g_k = (t - t_j)^k / k!
  const double s = t - intervalStart();
  double w = 1.0;
  for (int k = 0; k < prm_.p; ++k) {
    g[k] = w;
    w *= s / static_cast<double>(k + 1);
  }
}

void TaylorSeriesEstimator::estimate(double t, const VectorCRef& psi,
                                     VectorRef lambda_hat) const noexcept {
  estimateOf(t, psi, lambda_hat);
}

void TaylorSeriesEstimator::regressorTransposeTimes(double t, const VectorCRef& s_in,
                                                    VectorRef out) const noexcept {
  regressorTransposeTimesOf(t, s_in, out);
}

void TaylorSeriesEstimator::regressor(double t, MatrixRef W) const noexcept {
  W.setZero();
  const int p = prm_.p;
  const double s = t - intervalStart();
  for (int i = 0; i < r_; ++i) {
    double w = 1.0;
    for (int k = 0; k < p; ++k) {
      W(i, i * p + k) = w;
      w *= s / static_cast<double>(k + 1);
    }
  }
}

}  // namespace apfc

#include "apfc/control/composite_metric.hpp"

#include <cmath>

namespace apfc {

namespace {

constexpr double kGrid = 0.01;  // record grid [s] (the identifiability record's)

}  // namespace

CompositeMetric::CompositeMetric(int l, double rate, double forgetting, double cutoff,
                                 double cutoff_start, double cutoff_time)
    : l_(l),
      rate_(rate),
      beta_(forgetting),
      rho_f_(cutoff),
      rho0_(cutoff_time > 0.0 ? cutoff_start : cutoff),
      T_rho_(cutoff_time),
      rho_(rho0_),
      R_(Matrix::Zero(l, l)),
      A_(Matrix::Zero(l, l)),
      pv_(Vector::Zero(l)),
      llt_{Eigen::LLT<Matrix>(l), Eigen::LLT<Matrix>(l)},
      pivot_inv_{Vector::Zero(l), Vector::Zero(l)} {}

void CompositeMetric::reset(double t0) noexcept {
  t0_ = t_next_ = t0;
  R_.setZero();
  w_ = 0.0;
  w0_ = 1.0 / rate_;
  rho_ = rho0_;
  have_ = false;
}

void CompositeMetric::record(double t, const MatrixCRef& Yf) noexcept {
  // the step's forgetting, then the rectangle rule over one grid step
  const double decay = std::exp(-beta_ * kGrid);
  R_ *= decay;
  R_.selfadjointView<Eigen::Lower>().rankUpdate(Yf.transpose(), kGrid);
  w_ = decay * w_ + kGrid;
  w0_ *= std::exp(-rate_ * kGrid);
  t_next_ = t + kGrid;
  // the cutoff's schedule at the record's time
  if (T_rho_ > 0.0) rho_ = rho_f_ + (rho0_ - rho_f_) * std::exp(-(t - t0_) / T_rho_);
}

bool CompositeMetric::refresh(const MatrixCRef& De) noexcept {
  // P^-1 = (R + w0 D_e) / (w + w0) + rho D_e (lower triangle; the factor reads only that)
  const double c = 1.0 / (w_ + w0_);
  A_.triangularView<Eigen::Lower>() = c * R_ + (c * w0_ + rho_) * De;
  const int next = 1 - cur_;
  llt_[next].compute(A_);
  if (llt_[next].info() != Eigen::Success) return false;
  pivot_inv_[next] = llt_[next].matrixLLT().diagonal().cwiseInverse();
  cur_ = next;
  have_ = true;
  return true;
}

bool CompositeMetric::apply(VectorRef v) noexcept {
  if (!have_) return false;
  // P v = L^-T L^-1 v by the factor's two triangular solves, written out on L's columns (each
  // contiguous, column-major): forward by axpys, back by dot products, the pivots' reciprocals
  // from the refresh; the same O(l^2) per sample as a product with P and no O(l^3) inverse at the
  // refresh (Eigen's blocked solveInPlace was the previous route, bench/composite_metric.cpp)
  const Matrix& L = llt_[cur_].matrixLLT();
  const Vector& d = pivot_inv_[cur_];
  double* y = pv_.data();
  for (int i = 0; i < l_; ++i) y[i] = v[i];
  for (int j = 0; j < l_; ++j) {
    const double yj = y[j] * d[j];
    y[j] = yj;
    const double* c = L.data() + static_cast<Eigen::Index>(j) * l_;
    for (int i = j + 1; i < l_; ++i) y[i] -= yj * c[i];
  }
  for (int j = l_ - 1; j >= 0; --j) {
    const int m = l_ - 1 - j;
    const double s = m > 0 ? L.col(j).tail(m).dot(pv_.tail(m)) : 0.0;
    y[j] = (y[j] - s) * d[j];
  }
  v = rate_ * pv_;
  return true;
}

}  // namespace apfc

#include "apfc/control/composite_metric.hpp"

#include <cmath>

namespace apfc {

namespace {

constexpr double kGrid = 0.01;  // record grid [s] (the identifiability record's)

}  // namespace

CompositeMetric::CompositeMetric(int l, double rate, double forgetting, double cutoff)
    : l_(l),
      rate_(rate),
      beta_(forgetting),
      rho_(cutoff),
      R_(Matrix::Zero(l, l)),
      A_(Matrix::Zero(l, l)),
      pv_(Vector::Zero(l)),
      llt_{Eigen::LLT<Matrix>(l), Eigen::LLT<Matrix>(l)} {}

void CompositeMetric::reset(double t0) noexcept {
  t0_ = t_next_ = t0;
  R_.setZero();
  w_ = 0.0;
  w0_ = 1.0 / rate_;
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
}

bool CompositeMetric::refresh(const MatrixCRef& De) noexcept {
  // P^-1 = (R + w0 D_e) / (w + w0) + rho D_e (lower triangle; the factor reads only that)
  const double c = 1.0 / (w_ + w0_);
  A_.triangularView<Eigen::Lower>() = c * R_ + (c * w0_ + rho_) * De;
  const int next = 1 - cur_;
  llt_[next].compute(A_);
  if (llt_[next].info() != Eigen::Success) return false;
  cur_ = next;
  have_ = true;
  return true;
}

bool CompositeMetric::apply(VectorRef v) noexcept {
  if (!have_) return false;
  // P v by the factor's two triangular solves: the same O(l^2) per sample as a product with P,
  // and no O(l^3) inverse at the refresh
  pv_ = v;
  llt_[cur_].solveInPlace(pv_);
  v = rate_ * pv_;
  return true;
}

}  // namespace apfc

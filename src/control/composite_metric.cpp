#include "apfc/control/composite_metric.hpp"

#include <cmath>

#include "apfc/control/lower_cholesky.hpp"
#include "apfc/control/lower_rank_update.hpp"

namespace apfc {

namespace {

constexpr double kGrid = 0.01;  // record grid [s] (the identifiability record's)
// the largest n l whose Y_f^T copy the record keeps on the stack (the iiwa's 7 x 77: 539)
constexpr int kStackCopy = 1024;

}  // namespace

CompositeMetric::CompositeMetric(int l, double rate, double forgetting, double cutoff,
                                 double cutoff_start, double cutoff_time, double settle_time)
    : l_(l),
      rate_(rate),
      beta_(forgetting),
      rho_f_(cutoff),
      rho0_(cutoff_time > 0.0 ? cutoff_start : cutoff),
      T_rho_(cutoff_time),
      rho_(rho0_),
      settle_(settle_time),
      R_(Matrix::Zero(l, l)),
      A_(Matrix::Zero(l, l)),
      pv_(Vector::Zero(l)),
      L_{Matrix::Zero(l, l), Matrix::Zero(l, l)},
      Lt_{Matrix::Zero(l, l), Matrix::Zero(l, l)},
      pivot_inv_{Vector::Zero(l), Vector::Zero(l)} {}

void CompositeMetric::reset(double t0) noexcept {
  t0_ = t_next_ = t0;
  R_.setZero();
  w_ = 0.0;
  // the start term's weight (its settle time's when one is set: composite_gate.hpp, c2)
  w0_ = settle_ > 0.0 ? 1.0 / rate_ + settle_ : 1.0 / rate_;
  rho_ = rho0_;
  have_ = false;
}

void CompositeMetric::record(double t, const MatrixCRef& Yf, double weight) noexcept {
  // the step's forgetting, then the rectangle rule over one grid step (weight 1: kGrid's bits)
  // (R's lower triangle only: the rank update and the refresh read no other entry)
  const double decay = std::exp(-beta_ * kGrid);
  const int n = static_cast<int>(Yf.rows());
  if (n * l_ <= kStackCopy && Yf.outerStride() == n) {
    // both in one pass over the triangle, the same bits (lower_rank_update.hpp)
    double work[kStackCopy];
    lowerRankUpdate(R_.data(), l_, Yf.data(), n, decay, kGrid * weight, work);
  } else {
    for (int j = 0; j < l_; ++j) R_.col(j).tail(l_ - j) *= decay;
    R_.selfadjointView<Eigen::Lower>().rankUpdate(Yf.transpose(), kGrid * weight);
  }
  w_ = decay * w_ + kGrid;
  w0_ *= settle_ > 0.0 ? std::exp(-kGrid / settle_) : std::exp(-rate_ * kGrid);
  t_next_ = t + kGrid;
  // the cutoff's schedule at the record's time
  if (T_rho_ > 0.0) rho_ = rho_f_ + (rho0_ - rho_f_) * std::exp(-(t - t0_) / T_rho_);
}

bool CompositeMetric::refresh(const MatrixCRef& De) noexcept {
  // P^-1 = (R + w0 D_e) / (w + w0) + rho D_e (lower triangle; the factor reads only that)
  const double c = 1.0 / (w_ + w0_);
  const double s = c * w0_ + rho_;
  for (int j = 0; j < l_; ++j) {
    const int m = l_ - j;
    A_.col(j).tail(m) = c * R_.col(j).tail(m) + s * De.col(j).tail(m);
  }
  const int next = 1 - cur_;
  if (!lowerCholesky(A_.data(), l_, l_, L_[next].data(), Lt_[next].data(), pivot_inv_[next].data()))
    return false;
  cur_ = next;
  have_ = true;
  return true;
}

bool CompositeMetric::apply(VectorRef v) noexcept {
  if (!have_) return false;
  // P v = L^-T L^-1 v by the factor's two triangular solves, forward on L's columns and back on
  // those of L^T, the pivots' reciprocals from the refresh; the same O(l^2) per sample as a product
  // with P and no O(l^3) inverse at the refresh (Eigen's blocked solveInPlace was the previous
  // route, bench/composite_metric.cpp)
  pv_ = v;
  lowerCholeskySolve(L_[cur_].data(), Lt_[cur_].data(), pivot_inv_[cur_].data(), l_, pv_.data());
  v = rate_ * pv_;
  return true;
}

double CompositeMetric::weightedSquare(const MatrixCRef& Yf, MatrixRef work) const noexcept {
  if (!have_) return 0.0;
  // L z = y for each row y of Y_f, forward on L's columns (d_j = 1 / L_jj), then |z|^2 summed
  const int n = static_cast<int>(Yf.rows());
  const double* L = L_[cur_].data();
  const double* d = pivot_inv_[cur_].data();
  double sum = 0.0;
  for (int r = 0; r < n; ++r) {
    double* z = work.col(r).data();
    for (int j = 0; j < l_; ++j) z[j] = Yf(r, j);
    for (int j = 0; j < l_; ++j) {
      const double zj = z[j] * d[j];
      z[j] = zj;
      const double* lj = L + static_cast<Eigen::Index>(j) * l_;
      for (int i = j + 1; i < l_; ++i) z[i] -= lj[i] * zj;
      sum += zj * zj;
    }
  }
  return sum;
}

}  // namespace apfc

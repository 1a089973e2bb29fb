#include "apfc/control/tangent_prediction_filter.hpp"

#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "apfc/constraint/jacobian_rate.hpp"
#include "apfc/control/projected_regressors.hpp"
#include "apfc/model/joint_friction_model.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"

namespace apfc {

TangentPredictionFilter::TangentPredictionFilter(const RobotModel& model,
                                                 const HolonomicConstraint& constraint,
                                                 double filter_bandwidth, double filter_period)
    : model_(model),
      constraint_(constraint),
      n_(model.nq()),
      r_(constraint.dim()),
      l_(model.numParameters()),
      lf_(filter_bandwidth),
      period_(filter_period),
      rdata_(model.createData()),
      cdata_(constraint.createData()),
      J_(Matrix::Zero(r_, n_)),
      Jd_(Matrix::Zero(r_, n_)),
      A_(Matrix::Zero(r_, r_)),
      Ad_(Matrix::Zero(r_, r_)),
      Jp_(Matrix::Zero(n_, r_)),
      Jpd_(Matrix::Zero(n_, r_)),
      N_(Matrix::Zero(n_, n_)),
      Nd_(Matrix::Zero(n_, n_)),
      Phi_(Matrix::Zero(n_, l_)),
      Xi_(Matrix::Zero(n_, l_)),
      Yg_(Matrix::Zero(n_, l_)),
      Ytmp_(Matrix::Zero(n_, l_)),
      NPhi_(Matrix::Zero(n_, l_)),
      rr_(Matrix::Zero(r_, r_)),
      zero_n_(Vector::Zero(n_)),
      e_n_(Vector::Zero(n_)),
      v_n_(Vector::Zero(n_)),
      jp_(Vector::Zero(r_)),
      jm_(Vector::Zero(r_)),
      tau_k_(Vector::Zero(n_)),
      Yf_k_(Matrix::Zero(period_ > 0.0 ? n_ : 0, period_ > 0.0 ? l_ : 0)),
      tf_k_(Vector::Zero(period_ > 0.0 ? n_ : 0)),
      JJt_llt_(r_) {}

int TangentPredictionFilter::decimation(double h) const noexcept {
  if (!(period_ > 0.0) || !(h > 0.0)) return 1;
  const double k = std::round(period_ / h);
  return k >= 1.0 && k < 1e9 ? static_cast<int>(k) : 1;
}

namespace {

// r = 1: A = 1 / (J J^T), J^+ = J^T A, N = I - J^+ J, written out (the 1 x 1 factor and the small
// dynamic-size products cost more than these few dozen flops); false when J J^T <= 0, as the
// factor's test
bool projectorOne(int n, const double* J, double& A, double* Jp, double* N) noexcept {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += J[i] * J[i];
  if (s <= 0.0) return false;
  // (1 / sqrt(s))^2: the 1 x 1 factor's two solves on I, each a product with its pivot's
  // reciprocal (Eigen's triangular solve), the same bits as the route for r > 1
  const double inv = 1.0 / std::sqrt(s);
  A = inv * inv;
  for (int i = 0; i < n; ++i) Jp[i] = J[i] * A;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) N[j * n + i] = (i == j ? 1.0 : 0.0) - Jp[i] * J[j];
  return true;
}

// r = 1: Adot = -A (2 Jdot J^T) A, Jp_dot = Jdot^T A + J^T Adot, Ndot = -(Jp_dot J + J^+ Jdot)
void projectorRateOne(int n, const double* J, const double* Jd, double A, const double* Jp,
                      double& Ad, double* Jpd, double* Nd) noexcept {
  double d = 0.0;
  for (int i = 0; i < n; ++i) d += Jd[i] * J[i];
  Ad = -(A * (d + d)) * A;
  for (int i = 0; i < n; ++i) Jpd[i] = Jd[i] * A + J[i] * Ad;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) Nd[j * n + i] = -(Jpd[i] * J[j]) - Jp[i] * Jd[j];
}

}  // namespace

Status TangentPredictionFilter::kinematics(const VectorCRef& q, const VectorCRef& qd) noexcept {
  // A = (J J^T)^-1, J^+ = J^T A, N = I - J^+ J
  constraint_.jacobian(q, *cdata_, J_);
  if (r_ == 1) {
    if (!projectorOne(n_, J_.data(), A_(0, 0), Jp_.data(), N_.data()))
      return Status::SingularConstraint;
  } else {
    rr_.noalias() = J_ * J_.transpose();
    JJt_llt_.compute(rr_);
    if (JJt_llt_.info() != Eigen::Success) return Status::SingularConstraint;
    A_.setIdentity();
    JJt_llt_.solveInPlace(A_);
    Jp_.noalias() = J_.transpose() * A_;
    N_.setIdentity();
    N_.noalias() -= Jp_ * J_;
  }

  // Jdot from the constraint's kinematics at q (task constraints), else by polarization of its
  // Jdot qd, exact (constraint/jacobian_rate.hpp)
  apfc::jacobianRate(constraint_, q, qd, *cdata_, Jd_, v_n_, jp_, jm_);
  // Adot = -A (Jdot J^T + J Jdot^T) A, Jp_dot = Jdot^T A + J^T Adot, Ndot = -(Jp_dot J + J^+ Jdot)
  if (r_ == 1) {
    projectorRateOne(n_, J_.data(), Jd_.data(), A_(0, 0), Jp_.data(), Ad_(0, 0), Jpd_.data(),
                     Nd_.data());
  } else {
    rr_.noalias() = Jd_ * J_.transpose();
    Ad_ = rr_ + rr_.transpose();
    rr_.noalias() = A_ * Ad_;
    Ad_.noalias() = -rr_ * A_;
    Jpd_.noalias() = Jd_.transpose() * A_;
    Jpd_.noalias() += J_.transpose() * Ad_;
    Nd_.noalias() = -Jpd_ * J_;
    Nd_.noalias() -= Jp_ * Jd_;
  }

  // regressors from Y(q, qd, v, a) theta = M a + C(q, qd) v + G:
  //   G: Y(q, qd, 0, 0);  p = M qd: Y(q, qd, 0, qd) - Y_G;  (C^T qd)_i = qd^T (Y(q, qd, e_i, 0) -
  //   Y_G)
  // a serial chain has both in one pass (rbd/momentum_regressor.hpp), the same values to rounding
  if (const auto* chain = dynamic_cast<const rbd::ChainRobotModel*>(&model_)) {
    chain->momentumRegressors(q, qd, *rdata_, Phi_, Xi_);
    return Status::Ok;
  }
  // joint friction and armature around a chain: the chain's columns in one pass, then the joint
  // terms' own (p gets ia_k qd_k, the bias +tau_f(qd), as below)
  if (const auto* fm = dynamic_cast<const JointFrictionModel*>(&model_))
    if (const auto* chain = dynamic_cast<const rbd::ChainRobotModel*>(&fm->inner())) {
      const int li = fm->numInnerParameters();
      chain->momentumRegressors(q, qd, *static_cast<JointFrictionData&>(*rdata_).inner,
                                Phi_.leftCols(li), Xi_.leftCols(li));
      fm->frictionColumns(zero_n_, qd, Phi_.rightCols(3 * n_));
      fm->frictionColumns(qd, zero_n_, Xi_.rightCols(3 * n_));
      return Status::Ok;
    }
  model_.regressor(q, qd, zero_n_, zero_n_, *rdata_, Yg_);
  model_.regressor(q, qd, zero_n_, qd, *rdata_, Phi_);
  Phi_ -= Yg_;
  Xi_ = Yg_;
  for (int i = 0; i < n_; ++i) {
    e_n_.setZero();
    e_n_[i] = 1.0;
    model_.regressor(q, qd, e_n_, zero_n_, *rdata_, Ytmp_);
    Ytmp_ -= Yg_;
    Xi_.row(i).noalias() -= qd.transpose() * Ytmp_;
  }
  // Joint friction (model/joint_friction_model.hpp) is not part of C: the probes above read its
  // columns tau_f(e_i) as C e_i. The momentum balance p_dot = tau + J^T lambda + C^T qd - G -
  // tau_f(qd) needs +tau_f(qd): its columns at qd replace them (the armature column stays 0).
  if (const auto* fm = dynamic_cast<const JointFrictionModel*>(&model_))
    fm->frictionColumns(qd, zero_n_, Xi_.rightCols(3 * n_));
  return Status::Ok;
}

Status TangentPredictionFilter::initialState(const VectorCRef& q0, const VectorCRef& qd0,
                                             VectorRef x) noexcept {
  const Status st = kinematics(q0, qd0);
  if (st != Status::Ok) return st;
  const Eigen::Index nl = static_cast<Eigen::Index>(n_) * l_;
  // Psi(0) = -lambda_f N Phi(q0, qd0), so that W[N p] starts at N p(0); tau_f(0) = 0; P = N Phi;
  // T = 0 and h_s = 0: no sample taken yet; decimated, the held outputs 0 and c = 0
  x.setZero();
  Eigen::Map<Matrix> Psi(x.data(), n_, l_);
  Eigen::Map<Matrix> P(x.data() + nl + n_, n_, l_);
  P.noalias() = N_ * Phi_;
  Psi = -lf_ * P;
  return Status::Ok;
}

Status TangentPredictionFilter::evaluate(const VectorCRef& q, const VectorCRef& qd,
                                         const VectorCRef& tau, const VectorCRef& x, MatrixRef Yf,
                                         VectorRef tau_f, VectorRef xdot) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  const Eigen::Index nl = static_cast<Eigen::Index>(n_) * l_;
  const Eigen::Index base = 2 * nl + 2 * n_ + 1;  // the decimated part's start
  const bool sampled = x[2 * nl + 2 * n_] > 0.0;
  if (period_ > 0.0 && sampled && x[base + nl + n_] > 0.0) {
    // between filter samples: the outputs of the last one, the filter standing still; only the
    // torque recorded (advance()), for the mean at the next filter sample. xdot is left as the
    // last filter sample wrote it: advance() does not read it here (zeroing its 3 n l + 3 n + 2
    // entries was 11.6k of callgrind's instructions per held sample, docs/performance.md)
    Yf = Eigen::Map<const Matrix>(x.data() + base, n_, l_);
    tau_f = x.segment(base + nl, n_);
    tau_k_ = tau;
    return Status::Ok;
  }
  const Status st = kinematics(q, qd);
  if (st != Status::Ok) return st;
  const auto T = x.segment(2 * nl + n_, n_);
  Eigen::Map<Matrix> Psi_dot(xdot.data(), n_, l_);
  // Y_f = lambda_f N Phi + Psi and Psi_dot from N Phi and N Xi - Ndot Phi
  if (r_ == 1 && fused_) {
    filterColumnsOne(x, Yf, Psi_dot);
  } else {
    columns(x, Yf, Psi_dot);
  }
  tau_f = x.segment(nl, n_);
  // tau_f_dot = lambda_f (N tau - tau_f), with tau the mean of the last two torques after a
  // sampled step; P, T, h_s constant
  if (sampled) {
    v_n_ = 0.5 * (tau + T);
    e_n_.noalias() = N_ * v_n_;
  } else {
    e_n_.noalias() = N_ * tau;
  }
  xdot.segment(nl, n_) = lf_ * (e_n_ - x.segment(nl, n_));
  xdot.tail(xdot.size() - nl - n_).setZero();
  tau_k_ = tau;
  if (period_ > 0.0) {
    Yf_k_ = Yf;
    tf_k_ = tau_f;
  }
  return Status::Ok;
}

void TangentPredictionFilter::columns(const VectorCRef& x, MatrixRef Yf,
                                      MatrixRef Psi_dot) noexcept {
  const Eigen::Index nl = static_cast<Eigen::Index>(n_) * l_;
  const Eigen::Map<const Matrix> Psi(x.data(), n_, l_);
  const Eigen::Map<const Matrix> P(x.data() + nl + n_, n_, l_);
  const bool sampled = x[2 * nl + 2 * n_] > 0.0;
  // N Phi and N Xi - Ndot Phi through J (r x n), O(r n l) (control/projected_regressors.hpp)
  projectedRegressors(J_, Jd_, Jp_, Jpd_, N_, Nd_, Phi_, Xi_, NPhi_, Ytmp_);
  // Y_f = lambda_f N Phi + Psi, tau_f from the state; after a sampled step N Phi at t_k - h / 2,
  // the mean of the last two samples, as the held inputs delay Psi and tau_f (advance())
  Yf = Psi;
  if (sampled) {
    Yf += (0.5 * lf_) * NPhi_;
    Yf += (0.5 * lf_) * P;
  } else {
    Yf += lf_ * NPhi_;
  }
  // Psi_dot = lambda_f (N Xi - Ndot Phi - lambda_f N Phi - Psi)
  Ytmp_ -= lf_ * NPhi_;
  Ytmp_ -= Psi;
  Psi_dot = lf_ * Ytmp_;
}

namespace {

// filterColumnsOne's pass, N > 0 the joint count fixed at compile time (its loops unrolled, the same
// operations in the same order), N = 0 the count n at run time
template <int N>
void columnsOne(int n, int l, bool sampled, double lf, const double* J, const double* Jd,
                const double* Jp, const double* Jpd, const double* Phi, const double* Xi,
                const double* Psi, const double* P, double* NPhi, double* Yf, Eigen::Index yfs,
                double* Pd, Eigen::Index pds) noexcept {
  const int m = N > 0 ? N : n;
  const double half = 0.5 * lf;
  for (int k = 0; k < l; ++k) {
    const Eigen::Index o = static_cast<Eigen::Index>(k) * m;
    const double *phi = Phi + o, *xi = Xi + o, *psi = Psi + o;
    const double* p = P + o;
    double* np = NPhi + o;
    double* yf = Yf + k * yfs;
    double* pd = Pd + k * pds;
    double a = 0.0, bx = 0.0, bd = 0.0;
    for (int i = 0; i < m; ++i) {
      a += J[i] * phi[i];
      bx += J[i] * xi[i];
      bd += Jd[i] * phi[i];
    }
    const double b = bx - bd;
    for (int i = 0; i < m; ++i) {
      const double npi = phi[i] - Jp[i] * a;
      const double oi = (xi[i] - Jp[i] * b) + Jpd[i] * a;
      np[i] = npi;
      yf[i] = sampled ? (psi[i] + half * npi) + half * p[i] : psi[i] + lf * npi;
      pd[i] = lf * ((oi - lf * npi) - psi[i]);
    }
  }
}

#ifdef __SSE2__
// columnsOne<N> on the column pairs (k, k + 1), k < l - 1 even, one column in each lane of a
// two-double packet: every lane does its column's operations in columnsOne's order (the sums over
// i in order from 0, no FMA), so the same bits at half the instructions; returns the columns done
template <int N>
int columnsOnePairs(int l, bool sampled, double lf, const double* J, const double* Jd,
                    const double* Jp, const double* Jpd, const double* Phi, const double* Xi,
                    const double* Psi, const double* P, double* NPhi, double* Yf, Eigen::Index yfs,
                    double* Pd, Eigen::Index pds) noexcept {
  const __m128d lfv = _mm_set1_pd(lf), half = _mm_set1_pd(0.5 * lf);
  const auto pair = [](const double* c, Eigen::Index s) {
    return _mm_loadh_pd(_mm_load_sd(c), c + s);
  };
  int k = 0;
  for (; k + 1 < l; k += 2) {
    const Eigen::Index o = static_cast<Eigen::Index>(k) * N;
    const double *phi = Phi + o, *xi = Xi + o, *psi = Psi + o, *p = P + o;
    double *np = NPhi + o, *yf = Yf + k * yfs, *pd = Pd + k * pds;
    __m128d a = _mm_setzero_pd(), bx = _mm_setzero_pd(), bd = _mm_setzero_pd();
    for (int i = 0; i < N; ++i) {
      const __m128d ph = pair(phi + i, N), ji = _mm_set1_pd(J[i]);
      a = _mm_add_pd(a, _mm_mul_pd(ji, ph));
      bx = _mm_add_pd(bx, _mm_mul_pd(ji, pair(xi + i, N)));
      bd = _mm_add_pd(bd, _mm_mul_pd(_mm_set1_pd(Jd[i]), ph));
    }
    const __m128d b = _mm_sub_pd(bx, bd);
    for (int i = 0; i < N; ++i) {
      const __m128d jp = _mm_set1_pd(Jp[i]), ps = pair(psi + i, N);
      const __m128d npi = _mm_sub_pd(pair(phi + i, N), _mm_mul_pd(jp, a));
      const __m128d oi = _mm_add_pd(_mm_sub_pd(pair(xi + i, N), _mm_mul_pd(jp, b)),
                                    _mm_mul_pd(_mm_set1_pd(Jpd[i]), a));
      const __m128d y = sampled ? _mm_add_pd(_mm_add_pd(ps, _mm_mul_pd(half, npi)),
                                             _mm_mul_pd(half, pair(p + i, N)))
                                : _mm_add_pd(ps, _mm_mul_pd(lfv, npi));
      const __m128d d = _mm_mul_pd(lfv, _mm_sub_pd(_mm_sub_pd(oi, _mm_mul_pd(lfv, npi)), ps));
      _mm_store_sd(np + i, npi);
      _mm_storeh_pd(np + N + i, npi);
      _mm_store_sd(yf + i, y);
      _mm_storeh_pd(yf + yfs + i, y);
      _mm_store_sd(pd + i, d);
      _mm_storeh_pd(pd + pds + i, d);
    }
  }
  return k;
}
#endif

}  // namespace

void TangentPredictionFilter::filterColumnsOne(const VectorCRef& x, MatrixRef Yf,
                                               MatrixRef Psi_dot) noexcept {
  // columns() for r = 1 in one pass over the l columns, each n long: a = J Phi_k,
  // b = J Xi_k - Jdot Phi_k, N Phi_k = Phi_k - J^+ a, N Xi_k - Ndot Phi_k = Xi_k - J^+ b +
  // Jp_dot a (projected_regressors.hpp), then Y_f and Psi_dot as columns() forms them; the
  // iiwa's n = 7 unrolled
  const Eigen::Index nl = static_cast<Eigen::Index>(n_) * l_;
  const bool sampled = x[2 * nl + 2 * n_] > 0.0;
  const double *psi = x.data(), *P = x.data() + nl + n_;
  if (n_ != 7) {
    columnsOne<0>(n_, l_, sampled, lf_, J_.data(), Jd_.data(), Jp_.data(), Jpd_.data(), Phi_.data(),
                  Xi_.data(), psi, P, NPhi_.data(), Yf.data(), Yf.outerStride(), Psi_dot.data(),
                  Psi_dot.outerStride());
    return;
  }
  int k = 0;
#ifdef __SSE2__
  k = columnsOnePairs<7>(l_, sampled, lf_, J_.data(), Jd_.data(), Jp_.data(), Jpd_.data(),
                         Phi_.data(), Xi_.data(), psi, P, NPhi_.data(), Yf.data(), Yf.outerStride(),
                         Psi_dot.data(), Psi_dot.outerStride());
#endif
  // the columns left (the last of an odd l, or all without SSE2), one at a time
  const Eigen::Index o = static_cast<Eigen::Index>(k) * 7;
  columnsOne<7>(7, l_ - k, sampled, lf_, J_.data(), Jd_.data(), Jp_.data(), Jpd_.data(),
                Phi_.data() + o, Xi_.data() + o, psi + o, P + o, NPhi_.data() + o,
                Yf.data() + k * Yf.outerStride(), Yf.outerStride(),
                Psi_dot.data() + k * Psi_dot.outerStride(), Psi_dot.outerStride());
}

void TangentPredictionFilter::advance(double h, const VectorCRef& xdot,
                                      VectorRef x) const noexcept {
  // Psi and tau_f exactly for their inputs held over the sample; then the sample's N Phi and tau
  const Eigen::Index nl = static_cast<Eigen::Index>(n_) * l_;
  if (!(period_ > 0.0)) {
    const double c = -std::expm1(-lf_ * h) / lf_;
    x.head(nl + n_).noalias() += c * xdot.head(nl + n_);
    Eigen::Map<Matrix>(x.data() + nl + n_, n_, l_) = NPhi_;
    x.segment(2 * nl + n_, n_) = tau_k_;
    x[2 * nl + 2 * n_] = h;
    return;
  }
  // decimated: c counts the loop samples since the last filter sample, modulo k
  const Eigen::Index base = 2 * nl + 2 * n_ + 1;
  const int k = decimation(h);
  double& c_s = x[base + nl + n_];
  x.segment(2 * nl + n_, n_) = tau_k_;
  if (x[2 * nl + 2 * n_] > 0.0 && c_s > 0.0) {
    c_s = c_s + 1.0 >= k ? 0.0 : c_s + 1.0;
    return;
  }
  // a filter sample: the step over k h (k = 1: the undecimated step's bits), its outputs held
  const double hk = k * h;
  const double c = -std::expm1(-lf_ * hk) / lf_;
  x.head(nl + n_).noalias() += c * xdot.head(nl + n_);
  Eigen::Map<Matrix>(x.data() + nl + n_, n_, l_) = NPhi_;
  x[2 * nl + 2 * n_] = hk;
  Eigen::Map<Matrix>(x.data() + base, n_, l_) = Yf_k_;
  x.segment(base + nl, n_) = tf_k_;
  c_s = k > 1 ? 1.0 : 0.0;
}

}  // namespace apfc

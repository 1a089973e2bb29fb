#include "apfc/control/paper_controller.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace apfc {

namespace {

// restoring rate k_r of the inertia floor [1/s]; explicit Euler at 1 kHz needs k_r h < 1
constexpr double kInertiaFloorRate = 100.0;

}  // namespace

PaperController::PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                                 const PaperControllerParams& params)
    : model_(model),
      constraint_(constraint),
      prm_(params),
      n_(model.nq()),
      r_(constraint.dim()),
      l_(model.numParameters()),
      rp_(constraint.dim() * params.taylor.p),
      taylor_(constraint.dim(), params.taylor),
      desired_(model.nq(), constraint.dim(), constraint.sensorDim()),
      eig_(constraint.dim()),
      gram_eig_(model.numParameters()),
      Meig_(model.nq()),
      Mshift_llt_(model.nq()) {
  // the factorisations above are constructed sized in place: assigning a sized-but-not-computed
  // Eigen solver would copy its uninitialised info field
  if (constraint.nq() != n_)
    throw std::invalid_argument("constraint and model disagree on the number of joints");
  prm_.validate(n_, r_, l_);
  rdata_ = model.createData();
  cdata_ = constraint.createData();
  Gamma1_inv_ = prm_.Gamma1.inverse();
  Gamma3_inv_ = prm_.Gamma3.inverse();
  IpKf_ = Matrix::Identity(n_, n_) + prm_.K_f;
  B_identity_ = prm_.B.isIdentity(0.0);
  B_lu_.compute(prm_.B);
  xb1_.setZero(n_);
  xb2_.setZero(n_);
  qr_d_.setZero(n_);
  qr_dd_.setZero(n_);
  lambda_hat_.setZero(r_);
  Gamma_.setZero(n_);
  du_.setZero(n_);
  s_.setZero(r_);
  Jxb2_.setZero(r_);
  Kfxb2_.setZero(n_);
  wts_.setZero(rp_);
  tmp_n_.setZero(n_);
  ytx_.setZero(l_);
  Y_.setZero(n_, l_);
  J_.setZero(r_, n_);
  Y2_.setZero(n_, r_);
  Y2tY2_.setZero(r_, r_);

  // sensorless extensions: estimators, and the optional blocks of z after [theta; psi; eps]
  w_ = prm_.estimator == MultiplierEstimator::Blend ? prm_.blend.weight : 1.0;
  nz_ = l_ + rp_ + 1;
  if (usesModelMultiplier()) {
    mm_ = std::make_unique<ModelMultiplierEstimator>(model, constraint);
    if (prm_.model_multiplier.time_constant > 0.0) {
      off_mmf_ = nz_;
      nz_ += r_;
    }
    if (prm_.model_multiplier.torque == MultiplierTorque::Held) {
      off_held_ = nz_;
      nz_ += n_ + 1;
    }
  }
  if (usesObserver()) {
    obs_ = std::make_unique<MomentumObserver>(model, constraint, prm_.momentum_observer);
    off_obs_ = nz_;
    nz_ += n_;
  }
  if (prm_.adaptation == AdaptationLaw::Composite) {
    tpf_ = std::make_unique<TangentPredictionFilter>(model, constraint,
                                                     prm_.composite.filter_bandwidth);
    off_cmp_ = nz_;
    nz_ += tpf_->stateSize();
    off_gram_ = nz_;
    nz_ += l_ * l_;
  }
  lambda_meas_.setZero(r_);
  lambda_taylor_.setZero(r_);
  lambda_obs_.setZero(r_);
  lambda_raw_.setZero(r_);
  r_obs_.setZero(n_);
  tau_last_.setZero(n_);
  pe_.setZero(n_);
  tf_.setZero(n_);
  tmp_l_.setZero(l_);
  Yf_.setZero(n_, l_);
  Fmm_.setZero(n_, r_);
  gram_.setZero(l_, l_);
  q0_.setZero(n_);
  qd0_.setZero(n_);
  Mhat_.setZero(n_, n_);
  Mv_.setZero(n_, l_);
  Yz_.setZero(n_, l_);
  Mshift_.setZero(n_, n_);
  vmin_ = Vector::Ones(n_).normalized();
  zero_n_.setZero(n_);
  gmin_.setZero(l_);
  Ginv_g_.setZero(l_);
}

bool PaperController::usesTaylor() const {
  return prm_.estimator == MultiplierEstimator::Taylor ||
         prm_.estimator == MultiplierEstimator::Blend;
}

bool PaperController::usesModelMultiplier() const {
  return prm_.estimator == MultiplierEstimator::ModelMultiplier ||
         (prm_.estimator == MultiplierEstimator::Blend &&
          prm_.blend.source == MultiplierEstimator::ModelMultiplier);
}

bool PaperController::usesObserver() const {
  return prm_.estimator == MultiplierEstimator::MomentumObserver ||
         (prm_.estimator == MultiplierEstimator::Blend &&
          prm_.blend.source == MultiplierEstimator::MomentumObserver);
}

void PaperController::setInitialJointState(const Vector& q0, const Vector& qd0) {
  if (q0.size() != n_ || qd0.size() != n_)
    throw std::invalid_argument("initial joint state: expected q0 and qd0 of " +
                                std::to_string(n_) + " entries");
  if (!q0.allFinite() || !qd0.allFinite())
    throw std::invalid_argument("initial joint state: non-finite entry");
  q0_ = q0;
  qd0_ = qd0;
  have_q0_ = true;
}

void PaperController::setForceMeasurement(const VectorCRef& lambda_meas) noexcept {
  if (lambda_meas.size() == r_) lambda_meas_ = lambda_meas;
}

double PaperController::nextEventTime() const {
  return usesTaylor() ? taylor_.nextBoundary() : std::numeric_limits<double>::infinity();
}

void PaperController::initialState(double t0, VectorRef z) {
  z.head(l_) = prm_.theta_hat0;
  taylor_.reset(t0, z.segment(l_, rp_));
  z[l_ + rp_] = prm_.eps0;
  // optional blocks: filtered and held multipliers from zero, observer and composite filters from
  // the initial joint state (rest when none was given), empty identifiability record
  if (off_mmf_ >= 0) z.segment(off_mmf_, r_).setZero();
  if (off_held_ >= 0) z.segment(off_held_, n_ + 1).setZero();
  if (off_obs_ >= 0) {
    if (have_q0_)
      obs_->initialState(prm_.theta_hat0, q0_, qd0_, z.segment(off_obs_, n_));
    else
      z.segment(off_obs_, n_).setZero();
  }
  if (off_cmp_ >= 0) {
    auto x = z.segment(off_cmp_, tpf_->stateSize());
    if (!have_q0_ || tpf_->initialState(q0_, qd0_, x) != Status::Ok) x.setZero();
    z.segment(off_gram_, l_ * l_).setZero();
  }
}

void PaperController::applyEvent(VectorRef z) noexcept {
  taylor_.startNextInterval(z.segment(l_, rp_));
}

void PaperController::advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept {
  // adaptive laws by explicit Euler over the sample; eps by its exact exponential (eq. 35)
  z.head(l_ + rp_).noalias() += h * zdot.head(l_ + rp_);
  z[l_ + rp_] *= std::exp(-h / prm_.k_eps);
  // first-order filters exactly for an input held over the sample: x += T (1 - e^(-h/T)) xdot
  if (off_mmf_ >= 0) {
    const double T = prm_.model_multiplier.time_constant;
    z.segment(off_mmf_, r_).noalias() += (T * -std::expm1(-h / T)) * zdot.segment(off_mmf_, r_);
  }
  // the torque just computed is the one held over this sample
  if (off_held_ >= 0) {
    z.segment(off_held_, n_) = tau_last_;
    z[off_held_ + n_] = 1.0;
  }
  if (off_obs_ >= 0) z.segment(off_obs_, n_).noalias() += h * zdot.segment(off_obs_, n_);
  if (off_cmp_ >= 0) {
    const double lf = prm_.composite.filter_bandwidth;
    const int nx = tpf_->stateSize();
    z.segment(off_cmp_, nx).noalias() += (-std::expm1(-lf * h) / lf) * zdot.segment(off_cmp_, nx);
    z.segment(off_gram_, l_ * l_).noalias() += h * zdot.segment(off_gram_, l_ * l_);
  }
}

void PaperController::normalize(VectorRef z) const noexcept {
  double& eps = z[l_ + rp_];
  if (eps < prm_.eps_min) eps = prm_.eps_min;
  if (prm_.theta_min.size() == l_) {
    auto th = z.head(l_);
    th = th.cwiseMax(prm_.theta_min).cwiseMin(prm_.theta_max);
  }
}

Status PaperController::evaluate(double t, const VectorCRef& q, const VectorCRef& qd,
                                 const Reference& ref, const VectorCRef& z, VectorRef tau,
                                 VectorRef zdot) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  const auto theta_hat = z.head(l_);
  const auto psi_hat = z.segment(l_, rp_);
  eps_ = z[l_ + rp_];

  // tracking errors (eq. 24) and the reference velocity/acceleration of eq. 26
  xb1_ = q - ref.q;
  xb2_ = qd - ref.qd;
  xb2_.noalias() += prm_.P * xb1_;
  qr_d_ = ref.qd;
  qr_d_.noalias() -= prm_.P * xb1_;
  tmp_n_ = qd - ref.qd;
  qr_dd_ = ref.qdd;
  qr_dd_.noalias() -= prm_.P * tmp_n_;

  // Y1 = -Y(q, qd, qr_d, qr_dd) (eq. 26); tau starts as -Y1 theta_hat = Y theta_hat
  model_.regressor(q, qd, qr_d_, qr_dd_, *rdata_, Y_);
  tau.noalias() = Y_ * theta_hat;

  // constraint Jacobian, Y2 = K_f J^T (eq. 27), the multiplier estimate W_lambda psi_hat (eq. 10)
  constraint_.jacobian(q, *cdata_, J_);
  Y2_.noalias() = prm_.K_f * J_.transpose();
  const bool paper_estimator = prm_.estimator == MultiplierEstimator::Taylor;
  bool fixed_point = false;  // model multiplier of the current torque: solved once tau is built
  if (paper_estimator) {
    taylor_.estimate(t, psi_hat, lambda_hat_);
    tau.noalias() -= Y2_ * lambda_hat_;  // -Y3 psi_hat = -Y2 W_lambda psi_hat
  } else {
    // -Y2 lambda_hat with lambda_hat = (1 - w) W_lambda psi_hat + w lambda_obs (eq. 30)
    if (usesTaylor()) {
      taylor_.estimate(t, psi_hat, lambda_taylor_);
      tau.noalias() -= (1.0 - w_) * (Y2_ * lambda_taylor_);
    }
    if (prm_.estimator == MultiplierEstimator::Measured) {
      lambda_obs_ = lambda_meas_;  // the sensor's reading in place of W_lambda psi_hat
    } else if (usesObserver()) {
      const Status st =
          obs_->residual(theta_hat, q, qd, z.segment(off_obs_, n_), r_obs_, lambda_obs_);
      if (st != Status::Ok) return st;
    } else if (off_mmf_ >= 0) {
      lambda_obs_ = z.segment(off_mmf_, r_);  // filtered model multiplier: a state
    } else if (off_held_ >= 0 && z[off_held_ + n_] > 0.5) {
      // the previous sample's torque, held since: no loop
      const Status st = mm_->estimate(theta_hat, q, qd, z.segment(off_held_, n_), lambda_obs_);
      if (st != Status::Ok) return st;
    } else {
      fixed_point = true;
    }
    if (!fixed_point) tau.noalias() -= w_ * (Y2_ * lambda_obs_);
  }

  // desired force f_d (eq. 37) and the multipliers it stands for
  if (const Status s = desired_.evaluate(constraint_, *cdata_, q, J_, ref); s != Status::Ok)
    return s;
  tau.noalias() += IpKf_ * desired_.fD();
  tau.noalias() -= prm_.K_v * xb2_;

  // robust term (eq. 32, 34): rho = rho_lambda |Y2| + rho_f + eta
  double y2norm;
  if (r_ == 1) {
    y2norm = Y2_.norm();
  } else {
    Y2tY2_.noalias() = Y2_.transpose() * Y2_;
    eig_.compute(Y2tY2_, Eigen::EigenvaluesOnly);
    y2norm = std::sqrt(std::max(0.0, eig_.eigenvalues().maxCoeff()));
  }
  rho_ = prm_.rho_lambda * y2norm + prm_.rho_f + prm_.eta;
  const double denom = rho_ * xb2_.norm() + eps_ * eps_;
  if (denom > 0.0)
    du_ = (-rho_ * rho_ / denom) * xb2_;
  else
    du_.setZero();
  tau += du_;

  if (!paper_estimator) {
    // model multiplier of the current torque: with tau = tau0 - F lambda_obs, F = w K_f J^T, the
    // r-dim linear fixed point solved in closed form (ModelMultiplierEstimator), then applied
    if (fixed_point) {
      Fmm_ = w_ * Y2_;
      const Status st = mm_->estimateFixedPoint(theta_hat, q, qd, tau, Fmm_, lambda_obs_);
      if (st != Status::Ok) return st;
      tau.noalias() -= Fmm_ * lambda_obs_;
    }
    // the estimate eq. 30 used
    if (usesTaylor())
      lambda_hat_ = (1.0 - w_) * lambda_taylor_ + w_ * lambda_obs_;
    else
      lambda_hat_ = lambda_obs_;
    // filtered model multiplier: lambda_mm_dot = (lambda_raw - lambda_mm) / T, lambda_raw from
    // the torque applied now (current) or over the last sample (held)
    if (off_mmf_ >= 0) {
      Status st;
      if (off_held_ >= 0 && z[off_held_ + n_] > 0.5)
        st = mm_->estimate(theta_hat, q, qd, z.segment(off_held_, n_), lambda_raw_);
      else
        st = mm_->estimate(theta_hat, q, qd, tau, lambda_raw_);
      if (st != Status::Ok) return st;
      zdot.segment(off_mmf_, r_) =
          (lambda_raw_ - z.segment(off_mmf_, r_)) / prm_.model_multiplier.time_constant;
    }
    if (off_held_ >= 0) {
      tau_last_ = tau;  // latched by advance() as the next sample's held torque
      zdot.segment(off_held_, n_ + 1).setZero();
    }
  }

  // adaptive laws: theta_hat_dot = Gamma1^-1 Y1^T xb2 = -Gamma1^-1 Y^T xb2 (eq. 31)
  ytx_.noalias() = Y_.transpose() * xb2_;
  if (prm_.adaptation == AdaptationLaw::Composite) {
    // composite: + k_e Y_f^T e, e = Y_f theta_hat - tau_f in the tangent space of the constraint
    const int nx = tpf_->stateSize();
    const Status st =
        tpf_->evaluate(q, qd, tau, z.segment(off_cmp_, nx), Yf_, tf_, zdot.segment(off_cmp_, nx));
    if (st != Status::Ok) return st;
    pe_.noalias() = Yf_ * theta_hat;
    pe_ -= tf_;
    tmp_l_.noalias() = Yf_.transpose() * pe_;
    ytx_ += prm_.composite.gain * tmp_l_;
    // identifiability record: Gram_dot = Y_f^T Y_f
    Eigen::Map<Matrix> gram_dot(zdot.data() + off_gram_, l_, l_);
    gram_dot.noalias() = Yf_.transpose() * Yf_;
    gram_ = Eigen::Map<const Matrix>(z.data() + off_gram_, l_, l_);
  }
  zdot.head(l_).noalias() = -Gamma1_inv_ * ytx_;
  // inertia floor (Ioannou and Sun 1996, 8.5, on the convex set lambda_min(M(theta, q)) >= delta):
  // with g = d lambda_min / d theta = (M(.) v)^T v, M(theta) v = (Y(q, 0, 0, v) - Y(q, 0, 0, 0))
  // theta, v the unit eigenvector, below the floor the rate along Gamma1^-1 g is raised so that
  // g^T theta_hat_dot >= k_r (delta - lambda_min): the rate's part that lowers lambda_min goes,
  // and what the motion of q took is restored at rate k_r. Both move theta_hat towards the truth
  // (g^T theta_tilde >= lambda_min(M) - lambda_min(M_hat) > 0 when the truth is above the floor)
  floor_active_ = false;
  if (prm_.inertia_floor > 0.0) {
    model_.mass(theta_hat, q, *rdata_, Mhat_);
    Meig_.compute(Mhat_, Eigen::EigenvaluesOnly);  // (eigenvectors would allocate: Householder Q)
    mhat_min_ = Meig_.eigenvalues()[0];
    if (mhat_min_ <= prm_.inertia_floor) {
      // v by inverse iteration on the SPD M_hat - mu I, mu just below lambda_min (ratio ~1e-6 per
      // step), from the last call's v
      const double mu = mhat_min_ - 1e-6 * std::max(Meig_.eigenvalues()[n_ - 1], 1e-12);
      Mshift_ = Mhat_;
      Mshift_.diagonal().array() -= mu;
      Mshift_llt_.compute(Mshift_);
      if (Mshift_llt_.info() == Eigen::Success)
        for (int it = 0; it < 3; ++it) {
          Mshift_llt_.solveInPlace(vmin_);
          vmin_.normalize();
        }
      model_.regressor(q, zero_n_, zero_n_, vmin_, *rdata_, Mv_);
      model_.regressor(q, zero_n_, zero_n_, zero_n_, *rdata_, Yz_);
      Mv_ -= Yz_;
      gmin_.noalias() = Mv_.transpose() * vmin_;
      const double rate = gmin_.dot(zdot.head(l_));
      const double wanted = kInertiaFloorRate * (prm_.inertia_floor - mhat_min_);
      Ginv_g_.noalias() = Gamma1_inv_ * gmin_;
      const double gg = gmin_.dot(Ginv_g_);
      if (rate < wanted && gg > 0.0) {
        zdot.head(l_) += ((wanted - rate) / gg) * Ginv_g_;
        floor_active_ = true;
      }
    }
  }
  // box projection of theta_hat
  if (prm_.theta_min.size() == l_)
    projectRate(theta_hat, prm_.theta_min, prm_.theta_max, zdot.head(l_));
  // psi_hat_dot = Gamma3^-1 Y3^T xb2, Y3^T xb2 = W_lambda^T (J K_f xb2) (eq. 33)
  Kfxb2_.noalias() = prm_.K_f * xb2_;
  Jxb2_.noalias() = J_ * xb2_;
  s_.noalias() = J_ * Kfxb2_;
  if (usesTaylor()) {
    taylor_.regressorTransposeTimes(t, s_, wts_);
    zdot.segment(l_, rp_).noalias() = Gamma3_inv_ * wts_;
  } else {
    zdot.segment(l_, rp_).setZero();
  }
  // eps_dot = -eps / k_eps (eq. 35), zero at the floor
  zdot[l_ + rp_] = eps_ > prm_.eps_min ? -eps_ / prm_.k_eps : 0.0;
  // momentum observer: sdot = tau + C_hat^T qd - G_hat + r_obs + M(theta_hat_dot) qd
  if (off_obs_ >= 0)
    obs_->stateDerivative(theta_hat, zdot.head(l_), q, qd, tau, r_obs_, zdot.segment(off_obs_, n_));

  // actuator torques Gamma = B^-1 tau (eq. 15)
  if (B_identity_)
    Gamma_ = tau;
  else
    Gamma_ = B_lu_.solve(tau);

  if (!tau.allFinite() || !zdot.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

std::vector<std::string> PaperController::signalNames() const {
  std::vector<std::string> names = {"eps", "rho", "xb2_norm", "du_norm"};
  for (int i = 0; i < r_; ++i) names.push_back("J_xb2_" + std::to_string(i + 1));
  // extensions, only when configured (the paper's log columns are unchanged)
  if (prm_.estimator == MultiplierEstimator::Blend)
    for (int i = 0; i < r_; ++i) names.push_back("lambda_taylor_" + std::to_string(i + 1));
  if (prm_.estimator != MultiplierEstimator::Taylor)
    for (int i = 0; i < r_; ++i) names.push_back("lambda_obs_" + std::to_string(i + 1));
  if (prm_.adaptation == AdaptationLaw::Composite) {
    names.push_back("pe_norm");       // |Y_f theta_hat - tau_f| [N m]
    names.push_back("id_sigma_min");  // smallest singular value of the stacked Y_f so far
    names.push_back("id_rank");       // its numerical rank (identifiability(), same threshold)
  }
  if (prm_.inertia_floor > 0.0) names.push_back("mhat_min");  // lambda_min(M_hat) [kg m^2]
  return names;
}

void PaperController::signals(VectorRef out) const noexcept {
  out[0] = eps_;
  out[1] = rho_;
  out[2] = xb2_.norm();
  out[3] = du_.norm();
  for (int i = 0; i < r_; ++i) out[4 + i] = Jxb2_[i];
  int k = 4 + r_;
  if (prm_.estimator == MultiplierEstimator::Blend)
    for (int i = 0; i < r_; ++i) out[k++] = lambda_taylor_[i];
  if (prm_.estimator != MultiplierEstimator::Taylor)
    for (int i = 0; i < r_; ++i) out[k++] = lambda_obs_[i];
  if (prm_.adaptation == AdaptationLaw::Composite) {
    out[k++] = pe_.norm();
    // logging path, not the control loop: an l x l eigenvalue solve on a sized solver
    gram_eig_.compute(gram_, Eigen::EigenvaluesOnly);
    const auto& ev = gram_eig_.eigenvalues();
    out[k++] = std::sqrt(std::max(0.0, ev.minCoeff()));
    const double smax = std::sqrt(std::max(0.0, ev.maxCoeff()));
    int rank = 0;
    for (int i = 0; i < l_; ++i) {
      const double si = std::sqrt(std::max(0.0, ev[i]));
      if (si > 1e-8 * smax && si > 1e-12) ++rank;
    }
    out[k++] = rank;
  }
  if (prm_.inertia_floor > 0.0) out[k++] = mhat_min_;
}

Identifiability PaperController::identifiability(const VectorCRef& z) const {
  if (off_gram_ < 0) return Identifiability{};
  return apfc::identifiability(Eigen::Map<const Matrix>(z.data() + off_gram_, l_, l_));
}

}  // namespace apfc

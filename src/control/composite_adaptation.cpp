#include "apfc/control/composite_adaptation.hpp"

#include <Eigen/LU>
#include <cmath>

namespace apfc {

namespace {

constexpr double kRecordPeriod = 0.01;  // grid of the identifiability record [s]
constexpr double kSummaryPeriod = 0.1;  // refresh of its logged summary [s]

}  // namespace

CompositeAdaptation::CompositeAdaptation(const RobotModel& model,
                                         const HolonomicConstraint& constraint,
                                         const Vector& theta_hat0, const Matrix& Gamma1,
                                         const CompositeAdaptationParams& params)
    : n_(model.nq()),
      l_(model.numParameters()),
      theta_hat0_(theta_hat0),
      Gamma1_inv_(Gamma1.inverse()),
      prm_(params),
      tpf_(model, constraint, params.filter_bandwidth, params.filter_period),
      Yf_(Matrix::Zero(n_, l_)),
      tf_(Vector::Zero(n_)),
      pe_(Vector::Zero(n_)),
      ytx_(Vector::Zero(l_)),
      tmp_l_(Vector::Zero(l_)),
      gram_(Matrix::Zero(l_, l_)),
      gram_eig_(l_) {
  // a diagonal gain (the designed and the usual ones): its inverse applied entry by entry, the
  // same bits as the dense product (the other terms are exact zeros)
  diagonal_ = Gamma1_inv_.isDiagonal(0.0);
  Gamma1_inv_diag_ = Gamma1_inv_.diagonal();
  if (prm_.least_squares && prm_.gain > 0.0) {
    metric_ =
        std::make_unique<CompositeMetric>(l_, prm_.filter_bandwidth, prm_.forgetting, prm_.cutoff,
                                          prm_.cutoff_start, prm_.cutoff_time, prm_.settle_time);
    De_ = (prm_.filter_bandwidth / prm_.gain) * Gamma1;
    if (prm_.normalisation > 0.0)
      norm_ = std::make_unique<PredictionNormalisation>(n_, l_, prm_.normalisation,
                                                        prm_.normalise_record);
    if (prm_.gate > 0.0) gate_ = std::make_unique<CompositeGate>(prm_.gate, prm_.gate_time);
  }
}

void CompositeAdaptation::initialState(double t0, const JointStart& start, VectorRef x) {
  x.head(l_) = theta_hat0_;
  // the filters from the initial joint state (rest when none was given)
  auto xf = x.tail(tpf_.stateSize());
  if (!start.known || tpf_.initialState(start.q0, start.qd0, xf) != Status::Ok) xf.setZero();
  // an empty record
  gram_.setZero();
  t_rec_ = t_id_ = t0;
  id_sigma_min_ = id_rank_ = 0.0;
  pe_.setZero();
  if (metric_) metric_->reset(t0);
  if (gate_) gate_->reset(t0);
}

Status CompositeAdaptation::rate(const AdaptationPoint& p, const VectorCRef& x,
                                 VectorRef xdot) noexcept {
  // the tracking term Y^T xb2 of eq. 31
  ytx_.noalias() = p.Y.transpose() * p.xb2;
  // + k_e Y_f^T e, e = Y_f theta_hat - tau_f in the tangent space of the constraint
  const int nx = tpf_.stateSize();
  const Status st = tpf_.evaluate(p.q, p.qd, p.tau, x.tail(nx), Yf_, tf_, xdot.tail(nx));
  if (st != Status::Ok) return st;
  pe_.noalias() = Yf_ * x.head(l_);
  pe_ -= tf_;
  tmp_l_.noalias() = Yf_.transpose() * pe_;
  // the least-squares metric: - lambda_f P Y_f^T e beside the tracking term, else k_e in Gamma1's
  if (metric_) {
    // normalised (prediction_normalisation.hpp): the rate, and with normalise_record the record,
    // divided by m^2 = 1 + gamma_n tr(Y_f P Y_f^T) at the P before this sample's refresh
    const double m2 = norm_ ? norm_->update(*metric_, Yf_) : 1.0;
    // gated by the tracking error (composite_gate.hpp, c1; d: within its window): the record's increment and the term
    const double g = gate_ ? gate_->weight(p.xb2, p.t) : 1.0;
    if (metric_->due(p.t)) {
      if (norm_ && norm_->normalisesRecord()) {
        metric_->record(p.t, Yf_, g / m2);
      } else if (gate_) {
        metric_->record(p.t, Yf_, g);
      } else {
        metric_->record(p.t, Yf_);
      }
      metric_->refresh(De_);
    }
    metric_->apply(tmp_l_);
    if (norm_) tmp_l_ *= 1.0 / m2;
    if (gate_) tmp_l_ *= g;
  } else {
    ytx_ += prm_.gain * tmp_l_;
  }
  if (diagonal_) {
    xdot.head(l_) = -(Gamma1_inv_diag_.cwiseProduct(ytx_));
  } else {
    xdot.head(l_).noalias() = -Gamma1_inv_ * ytx_;
  }
  if (metric_) xdot.head(l_) -= tmp_l_;
  if (p.t >= t_rec_ + kRecordPeriod) record(p.t);
  return Status::Ok;
}

void CompositeAdaptation::record(double t) noexcept {
  gram_.selfadjointView<Eigen::Lower>().rankUpdate(Yf_.transpose(), t - t_rec_);
  gram_.triangularView<Eigen::StrictlyUpper>() = gram_.transpose();
  t_rec_ = t;
}

void CompositeAdaptation::summarise() const noexcept {
  // summary for the log: an l x l eigenvalue solve on a sized solver, at most every 0.1 s of
  // records, made when the signals are read rather than in the sample that records
  if (t_rec_ < t_id_ + kSummaryPeriod) return;
  t_id_ = t_rec_;
  gram_eig_.compute(gram_, Eigen::EigenvaluesOnly);
  const auto& ev = gram_eig_.eigenvalues();
  id_sigma_min_ = std::sqrt(std::max(0.0, ev.minCoeff()));
  const double smax = std::sqrt(std::max(0.0, ev.maxCoeff()));
  int rank = 0;
  for (int i = 0; i < l_; ++i) {
    const double si = std::sqrt(std::max(0.0, ev[i]));
    if (si > 1e-8 * smax && si > 1e-12) ++rank;
  }
  id_rank_ = rank;
}

void CompositeAdaptation::advance(double h, const VectorCRef& xdot, VectorRef x) const noexcept {
  // theta_hat by explicit Euler; the first-order filters exactly for a ramp input
  x.head(l_).noalias() += h * xdot.head(l_);
  const int nx = tpf_.stateSize();
  tpf_.advance(h, xdot.tail(nx), x.tail(nx));
}

std::vector<std::string> CompositeAdaptation::signalNames() const {
  // |Y_f theta_hat - tau_f| [N m]; smallest singular value of the stacked Y_f so far; its rank
  return {"pe_norm", "id_sigma_min", "id_rank"};
}

void CompositeAdaptation::signals(VectorRef out) const noexcept {
  summarise();
  out[0] = pe_.norm();
  out[1] = id_sigma_min_;
  out[2] = id_rank_;
}

}  // namespace apfc

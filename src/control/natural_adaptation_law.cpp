#include "apfc/control/natural_adaptation_law.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "apfc/core/finite_sum.hpp"
#include "apfc/model/rbd/pseudo_inertia.hpp"
#include "gemv_order.hpp"

namespace apfc {

namespace {

// largest |log| of a scalar step (natural_adaptation.hpp's trust region)
constexpr double kMaxLog = 10.0;
// smallest ratio of a pseudo-inertia's eigenvalues kept
constexpr double kMinRatio = 1e-10;

}  // namespace

void naturalLayout(const RobotModel& model, int& links, int& extra) {
  static const char* const kBody[10] = {"m",   "mcx", "mcy", "mcz", "Ixx",
                                        "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  const int n = model.nq(), l = model.numParameters();
  const std::vector<std::string> names = model.parameterNames();
  bool full = l >= 10 * n && static_cast<int>(names.size()) == l;
  for (int i = 0; full && i < n; ++i)
    for (int k = 0; full && k < 10; ++k)
      full = names[10 * i + k] == std::string(kBody[k]) + std::to_string(i + 1);
  if (!full)
    throw std::invalid_argument(
        "adaptation: the natural law needs the 10 inertial parameters of every link first "
        "(robot.parameterization: full)");
  links = n;
  extra = l - 10 * n;
}

Vector naturalGammaFromGamma1(const Matrix& Gamma1, const Vector& theta_hat0, int links,
                              int extra) {
  Vector gamma(links + extra);
  for (int i = 0; i < links; ++i) {
    const double m = theta_hat0(10 * i);
    gamma(i) = Gamma1(10 * i, 10 * i) * m * m;
  }
  for (int j = 0; j < extra; ++j) {
    const int k = 10 * links + j;
    gamma(links + j) = Gamma1(k, k) * theta_hat0(k) * theta_hat0(k);
  }
  return gamma;
}

std::string naturalStartProblem(const Vector& theta_hat0, int links, int extra) {
  if (theta_hat0.size() != 10 * links + extra)
    return "expected " + std::to_string(10 * links + extra) + " entries";
  for (int i = 0; i < links; ++i) {
    const double ev = rbd::pseudoInertiaMinEigenvalue(theta_hat0.segment<10>(10 * i));
    if (!(ev > 0.0))
      return "link " + std::to_string(i + 1) +
             ": not physically consistent (pseudo-inertia lambda_min " + std::to_string(ev) +
             "), which the natural law needs";
  }
  for (int j = 0; j < extra; ++j)
    if (!(theta_hat0(10 * links + j) > 0.0)) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", theta_hat0(10 * links + j));
      return "parameter " + std::to_string(10 * links + j + 1) + " is " + value +
             ": the natural law moves friction and armature on a log scale and needs values > 0 "
             "(a joint without friction or armature: give it a small positive start)";
    }
  return {};
}

NaturalAdaptationLaw::NaturalAdaptationLaw(const RobotModel& model,
                                           const HolonomicConstraint& constraint,
                                           const Vector& theta_hat0, const Vector& gamma,
                                           const CompositeAdaptationParams* composite,
                                           const NaturalLawOptions& options)
    : n_(model.nq()),
      l_(model.numParameters()),
      theta_hat0_(theta_hat0),
      gamma_(gamma),
      step_(pseudoInertiaStepFunction(options.step)),
      metric_every_(options.metric_every) {
  if (metric_every_ < 1) throw std::invalid_argument("natural.metric_every: expected >= 1");
  naturalLayout(model, links_, extra_);
  if (gamma_.size() != links_ + extra_)
    throw std::invalid_argument("natural.gamma: expected " + std::to_string(links_ + extra_) +
                                " entries (one per link, then one per extra parameter), got " +
                                std::to_string(gamma_.size()));
  if (!(gamma_.array() > 0.0).all() || !gamma_.allFinite())
    throw std::invalid_argument("natural.gamma: expected finite entries > 0");
  if (theta_hat0_.size() != l_)
    throw std::invalid_argument("theta_hat0: expected " + std::to_string(l_) + " entries");
  const std::string bad = naturalStartProblem(theta_hat0_, links_, extra_);
  if (!bad.empty()) throw std::invalid_argument("theta_hat0: " + bad);
  pi_min_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < links_; ++i)
    pi_min_ = std::min(pi_min_, rbd::pseudoInertiaMinEigenvalue(theta_hat0_.segment<10>(10 * i)));
  if (composite) {
    k_e_ = composite->gain;
    lf_ = composite->filter_bandwidth;
    tpf_ =
        std::make_unique<TangentPredictionFilter>(model, constraint, lf_, composite->filter_period);
    if (composite->least_squares && k_e_ > 0.0) {
      metric_ = std::make_unique<CompositeMetric>(l_, lf_, composite->forgetting, composite->cutoff,
                                                  composite->cutoff_start, composite->cutoff_time,
                                                  composite->settle_time);
      De_ = Matrix::Zero(l_, l_);
      if (composite->normalisation > 0.0)
        norm_ = std::make_unique<PredictionNormalisation>(n_, l_, composite->normalisation,
                                                          composite->normalise_record);
      if (composite->gate > 0.0)
        gate_ = std::make_unique<CompositeGate>(composite->gate, composite->gate_time);
    }
  }
  gc_ = Vector::Zero(l_);
  Yf_ = Matrix::Zero(n_, l_);
  tf_ = Vector::Zero(n_);
  pe_ = Vector::Zero(n_);
  g_ = Vector::Zero(l_);
  J_last_.assign(links_, Eigen::Matrix4d::Zero());
  stepped_.assign(links_, 0);
}

void NaturalAdaptationLaw::initialState(double t0, const JointStart& start, VectorRef x) {
  x.head(l_) = theta_hat0_;
  if (tpf_) {
    auto xf = x.tail(tpf_->stateSize());
    if (!start.known || tpf_->initialState(start.q0, start.qd0, xf) != Status::Ok) xf.setZero();
  }
  pe_.setZero();
  refreshes_ = 0;
  if (metric_) metric_->reset(t0);
  if (gate_) gate_->reset(t0);
}

void NaturalAdaptationLaw::plainMetric(const VectorCRef& x) noexcept {
  // lambda_f / k_e times the natural law's metric: gamma_i tr(J^-1 A J^-1 B) per link,
  // gamma_j / x_j^2 per scalar (the rate -gamma^-1 metric^-1 g of the tracking form)
  const double c = lf_ / k_e_;
  for (int i = 0; i < links_; ++i)
    De_.block<10, 10>(10 * i, 10 * i) = (c * gamma_(i)) * rbd::logDetMetric(x.segment<10>(10 * i));
  for (int j = 0; j < extra_; ++j) {
    const int k = 10 * links_ + j;
    De_(k, k) = c * gamma_(links_ + j) / (x(k) * x(k));
  }
}

Status NaturalAdaptationLaw::rate(const AdaptationPoint& p, const VectorCRef& x,
                                  VectorRef xdot) noexcept {
  // the Euclidean gradient: tracking term Y^T xb2 (eq. 31), + k_e Y_f^T e (composite)
  // (the iiwa's n = 7 by the fixed-size products of gemv_order.hpp: the same sums in their order)
  const bool seven = n_ == 7;
  if (seven) {
    detail::productTransposed<7>(l_, p.Y.data(), p.xb2.data(), g_.data());
  } else {
    g_.noalias() = p.Y.transpose() * p.xb2;
  }
  if (tpf_) {
    const int nx = tpf_->stateSize();
    const Status st = tpf_->evaluate(p.q, p.qd, p.tau, x.tail(nx), Yf_, tf_, xdot.tail(nx));
    if (st != Status::Ok) return st;
    if (seven) {
      detail::productMinus<7>(l_, Yf_.data(), x.data(), tf_.data(), pe_.data());
    } else {
      pe_.noalias() = Yf_ * x.head(l_);
      pe_ -= tf_;
    }
    if (metric_) {
      // normalised per direction: its rate lambda_f P Y_f^T e, added after the tracking term's
      if (seven) {
        detail::productTransposed<7>(l_, Yf_.data(), pe_.data(), gc_.data());
      } else {
        gc_.noalias() = Yf_.transpose() * pe_;
      }
      // normalised: m^2 = 1 + gamma_n tr(Y_f P Y_f^T) with the P in effect before this sample's
      // refresh (prediction_normalisation.hpp), the rate and (normalise_record) the record / m^2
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
        // D_e at theta_hat on every metric_every_-th refresh (theta_hat moves O(h) a sample)
        if (refreshes_ == 0) plainMetric(x.head(l_));
        if (++refreshes_ == metric_every_) refreshes_ = 0;
        metric_->refresh(De_);
      }
      metric_->apply(gc_);
      if (norm_) gc_ *= 1.0 / m2;
      if (gate_) gc_ *= g;
      if (!allEntriesFinite(gc_)) return Status::NonFinite;
    } else {
      if (seven) {
        detail::productTransposed<7>(l_, Yf_.data(), pe_.data(), gc_.data());
        g_ += k_e_ * gc_;
      } else {
        g_.noalias() += k_e_ * (Yf_.transpose() * pe_);
      }
    }
  }
  if (!allEntriesFinite(g_)) return Status::NonFinite;
  // the natural gradient: J_dot = -gamma^-1 J G J per link, x_dot = -x^2 g / gamma per scalar
  for (int i = 0; i < links_; ++i) {
    const Eigen::Matrix4d J = rbd::pseudoInertia(x.segment<10>(10 * i));
    const Eigen::Matrix4d G = rbd::pseudoInertiaDual(g_.segment<10>(10 * i));
    const Eigen::Matrix4d Jd = -(J * G * J) / gamma_(i);
    xdot.segment<10>(10 * i) = rbd::parametersFromPseudoInertia(Jd);
  }
  for (int j = 0; j < extra_; ++j) {
    const int k = 10 * links_ + j;
    xdot(k) = -x(k) * x(k) * g_(k) / gamma_(links_ + j);
  }
  if (metric_) xdot.head(l_) -= gc_;
  return Status::Ok;
}

void NaturalAdaptationLaw::advance(double h, const VectorCRef& xdot, VectorRef x) const noexcept {
  // each link by the exponential map of the log-det metric along the held rate
  // (pseudo_inertia_step.hpp) or its retraction (pseudo_inertia_retraction.hpp, options.step);
  // its smallest eigenvalue, a logged signal, is computed in signals()
  for (int i = 0; i < links_; ++i) {
    const Eigen::Matrix4d J = rbd::pseudoInertia(x.segment<10>(10 * i));
    const Eigen::Matrix4d Jd = rbd::pseudoInertia(xdot.segment<10>(10 * i));
    Eigen::Matrix4d Jp;
    if (!step_(J, Jd, h, Jp)) {
      // an estimate that is not consistent (only reachable from outside the law): Euler
      x.segment<10>(10 * i) += h * xdot.segment<10>(10 * i);
      stepped_[i] = 0;
      continue;
    }
    stepped_[i] = 1;
    J_last_[i] = Jp;
    if (Jp.allFinite()) x.segment<10>(10 * i) = rbd::parametersFromPseudoInertia(Jp);
  }
  pi_stale_ = true;
  // each scalar multiplicatively: x+ = x exp(h x_dot / x)
  for (int j = 0; j < extra_; ++j) {
    const int k = 10 * links_ + j;
    if (x(k) > 0.0) {
      const double mu = std::max(-kMaxLog, std::min(kMaxLog, h * xdot(k) / x(k)));
      x(k) *= std::exp(mu);
    } else {
      x(k) += h * xdot(k);
    }
  }
  // the first-order filters exactly for a ramp input
  if (tpf_) {
    const int nx = tpf_->stateSize();
    tpf_->advance(h, xdot.tail(nx), x.tail(nx));
  }
}

std::vector<std::string> NaturalAdaptationLaw::signalNames() const {
  if (norm_ && gate_) return {"pi_lambda_min", "pe_norm", "pe_m2", "pe_gate"};
  if (gate_) return {"pi_lambda_min", "pe_norm", "pe_gate"};
  if (norm_) return {"pi_lambda_min", "pe_norm", "pe_m2"};
  if (tpf_) return {"pi_lambda_min", "pe_norm"};
  return {"pi_lambda_min"};
}

void NaturalAdaptationLaw::signals(VectorRef out) const noexcept {
  if (pi_stale_) {
    // the smallest eigenvalue of the pseudo-inertias the last step made (links it stepped)
    pi_min_ = std::numeric_limits<double>::infinity();
    for (int i = 0; i < links_; ++i) {
      if (!stepped_[i]) continue;
      eig_.compute(J_last_[i]);
      pi_min_ =
          std::min(pi_min_, std::max(eig_.eigenvalues()(0), kMinRatio * eig_.eigenvalues()(3)));
    }
    pi_stale_ = false;
  }
  out[0] = pi_min_;
  if (tpf_) out[1] = pe_.norm();
  if (norm_) out[2] = norm_->squared();
  if (gate_) out[norm_ ? 3 : 2] = gate_->last();
}

}  // namespace apfc

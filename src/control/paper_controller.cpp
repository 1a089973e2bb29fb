#include "apfc/control/paper_controller.hpp"

#include <stdexcept>
#include <string>

#include "apfc/control/composite_adaptation.hpp"
#include "apfc/control/inertia_floor.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/control/paper_controller_failure.hpp"
#include "apfc/estimation/blend_source.hpp"
#include "apfc/estimation/filtered_source.hpp"
#include "apfc/estimation/measured_source.hpp"
#include "apfc/estimation/model_multiplier_source.hpp"
#include "apfc/estimation/observer_source.hpp"
#include "apfc/estimation/taylor_source.hpp"

namespace apfc {

namespace {

// the model multiplier of the current or the held torque, filtered when time_constant > 0
std::unique_ptr<MultiplierSource> modelMultiplier(const RobotModel& model,
                                                  const HolonomicConstraint& constraint,
                                                  const ModelMultiplierParams& p) {
  std::unique_ptr<MultiplierSource> raw;
  if (p.torque == MultiplierTorque::Held)
    raw = std::make_unique<HeldTorqueMultiplier>(model, constraint);
  else
    raw = std::make_unique<CurrentTorqueMultiplier>(model, constraint);
  if (p.time_constant <= 0.0) return raw;
  return std::make_unique<FilteredSource>(constraint.dim(), model.nq(), p.time_constant,
                                          std::move(raw));
}

std::unique_ptr<MultiplierSource> source(const RobotModel& model,
                                         const HolonomicConstraint& constraint,
                                         const PaperControllerParams& p, MultiplierEstimator e) {
  const int r = constraint.dim();
  switch (e) {
    case MultiplierEstimator::Taylor:
      return std::make_unique<TaylorSource>(r, p.taylor, p.K_f, p.Gamma3);
    case MultiplierEstimator::ModelMultiplier:
      return modelMultiplier(model, constraint, p.model_multiplier);
    case MultiplierEstimator::MomentumObserver:
      return std::make_unique<ObserverSource>(model, constraint, p.momentum_observer);
    case MultiplierEstimator::Measured:
      return std::make_unique<MeasuredSource>(r);
    case MultiplierEstimator::Blend:
      break;
  }
  throw std::invalid_argument(std::string("blend.source: cannot be ") + toString(e));
}

}  // namespace

std::unique_ptr<MultiplierSource> makeMultiplierSource(const RobotModel& model,
                                                       const HolonomicConstraint& constraint,
                                                       const PaperControllerParams& p) {
  if (p.estimator != MultiplierEstimator::Blend) return source(model, constraint, p, p.estimator);
  // (1 - w) W_lambda psi_hat + w lambda_obs
  return std::make_unique<BlendSource>(constraint.dim(), model.nq(), p.blend.weight,
                                       source(model, constraint, p, MultiplierEstimator::Taylor),
                                       source(model, constraint, p, p.blend.source));
}

std::unique_ptr<ParameterAdaptation> makeParameterAdaptation(const RobotModel& model,
                                                             const HolonomicConstraint& constraint,
                                                             const PaperControllerParams& p) {
  if (p.adaptation == AdaptationLaw::Composite)
    return std::make_unique<CompositeAdaptation>(model, constraint, p.theta_hat0, p.Gamma1,
                                                 p.composite);
  if (p.adaptation == AdaptationLaw::Natural || p.adaptation == AdaptationLaw::NaturalComposite) {
    // the log-det law on the pseudo-inertias; gamma from Gamma1 unless given
    int links = 0, extra = 0;
    naturalLayout(model, links, extra);
    const Vector gamma = p.natural_gamma.size() > 0
                             ? p.natural_gamma
                             : naturalGammaFromGamma1(p.Gamma1, p.theta_hat0, links, extra);
    const bool comp = p.adaptation == AdaptationLaw::NaturalComposite;
    return std::make_unique<NaturalAdaptationLaw>(model, constraint, p.theta_hat0, gamma,
                                                  comp ? &p.composite : nullptr);
  }
  return std::make_unique<GradientAdaptation>(p.theta_hat0, p.Gamma1);
}

std::vector<std::unique_ptr<ParameterProjector>> makeParameterProjectors(
    const RobotModel& model, const PaperControllerParams& p) {
  // the inertia floor acts on the law's rate, the box last (it must have the final word)
  std::vector<std::unique_ptr<ParameterProjector>> out;
  if (p.inertia_floor > 0.0)
    out.push_back(std::make_unique<InertiaFloor>(model, p.inertia_floor, p.Gamma1));
  if (p.theta_min.size() == model.numParameters())
    out.push_back(std::make_unique<BoxProjector>(p.theta_min, p.theta_max));
  return out;
}

PaperController::PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                                 const PaperControllerParams& params)
    : PaperController(model, constraint, params, nullptr) {}

PaperController::PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                                 const PaperControllerParams& params,
                                 std::unique_ptr<MultiplierSource> source)
    : law_(model, constraint, params),
      data_(law_),
      adaptation_(makeParameterAdaptation(model, constraint, law_.params())),
      source_(source ? std::move(source) : makeMultiplierSource(model, constraint, law_.params())),
      projectors_(makeParameterProjectors(model, law_.params())),
      q0_(Vector::Zero(model.nq())),
      qd0_(Vector::Zero(model.nq())),
      model_(model),
      constraint_(constraint),
      last_q_(Vector::Zero(model.nq())),
      last_theta_(Vector::Zero(model.numParameters())) {
  // z laid out by the parts' declared sizes
  auto place = [this](int size) {
    const Block b{nz_, size};
    nz_ += size;
    return b;
  };
  adapt_blk_ = place(adaptation_->stateSize());
  source_blk_ = place(source_->stateSize());
  eps_blk_ = place(1);
  n_src_signals_ = static_cast<int>(source_->signalNames().size());
  n_adapt_signals_ = static_cast<int>(adaptation_->signalNames().size());
  for (const auto& p : projectors_)
    n_proj_signals_.push_back(static_cast<int>(p->signalNames().size()));
}

PaperController::~PaperController() = default;

void PaperController::setInitialJointState(const Vector& q0, const Vector& qd0) {
  const int n = nq();
  if (q0.size() != n || qd0.size() != n)
    throw std::invalid_argument("initial joint state: expected q0 and qd0 of " + std::to_string(n) +
                                " entries");
  if (!q0.allFinite() || !qd0.allFinite())
    throw std::invalid_argument("initial joint state: non-finite entry");
  q0_ = q0;
  qd0_ = qd0;
  have_q0_ = true;
}

void PaperController::setForceMeasurement(const VectorCRef& lambda_meas) noexcept {
  if (source_->usesForceMeasurement() && !source_->setForceMeasurement(lambda_meas))
    pending_ = Status::SizeMismatch;
}

void PaperController::initialState(double t0, VectorRef z) {
  const JointStart start{params().theta_hat0, q0_, qd0_, have_q0_};
  adaptation_->initialState(t0, start, z.segment(adapt_blk_.offset, adapt_blk_.size));
  source_->initialState(t0, start, z.segment(source_blk_.offset, source_blk_.size));
  z[eps_blk_.offset] = params().eps0;
  for (auto& p : projectors_) p->reset();
  pending_ = Status::Ok;
}

void PaperController::applyEvent(VectorRef z) noexcept {
  source_->applyEvent(z.segment(source_blk_.offset, source_blk_.size));
}

void PaperController::advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept {
  // each part over the sample: its own exact step (eps by its exponential, eq. 35)
  const Block a = adapt_blk_, s = source_blk_;
  adaptation_->advance(h, zdot.segment(a.offset, a.size), z.segment(a.offset, a.size));
  source_->advance(h, zdot.segment(s.offset, s.size), z.segment(s.offset, s.size));
  z[eps_blk_.offset] = law_.advanceEps(h, z[eps_blk_.offset]);
}

void PaperController::normalize(VectorRef z) const noexcept {
  z[eps_blk_.offset] = law_.clampEps(z[eps_blk_.offset]);
  for (const auto& p : projectors_) p->clamp(z.head(numParameters()));
}

Status PaperController::evaluate(double t, const VectorCRef& q, const VectorCRef& qd,
                                 const Reference& ref, const VectorCRef& z, VectorRef tau,
                                 VectorRef zdot) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  Status st = pending_;
  pending_ = Status::Ok;
  if (st == Status::Ok) st = evaluateParts(t, q, qd, ref, z, tau, zdot);
  if (st == Status::Ok && !(tau.allFinite() && zdot.allFinite())) st = Status::NonFinite;
  if (st != Status::Ok) {
    // a defined output on failure: no torque, no change of state
    tau.setZero();
    zdot.setZero();
    data_.Gamma.setZero();
  }
  return st;
}

Status PaperController::evaluateParts(double t, const VectorCRef& q, const VectorCRef& qd,
                                      const Reference& ref, const VectorCRef& z, VectorRef tau,
                                      VectorRef zdot) noexcept {
  const int l = numParameters();
  const VectorCRef xa = z.segment(adapt_blk_.offset, adapt_blk_.size);
  const VectorCRef xs = z.segment(source_blk_.offset, source_blk_.size);
  const VectorCRef theta_hat = z.head(l);
  auto xa_dot = zdot.segment(adapt_blk_.offset, adapt_blk_.size);
  auto xs_dot = zdot.segment(source_blk_.offset, source_blk_.size);
  const double eps = z[eps_blk_.offset];
  last_q_ = q;
  last_theta_ = theta_hat;
  last_eps_ = eps;

  // the multiplier estimate lambda_hat = a + B_tau tau, then the torque of eq. 30
  Status st = source_->estimate(t, q, qd, theta_hat, xs, data_.a, data_.B_tau);
  if (st == Status::Ok)
    st = law_.update(q, qd, ref, theta_hat, eps, source_->dependsOnTorque(), data_, tau);
  if (st != Status::Ok) return st;

  // theta_hat_dot (eq. 31 or composite), then each projection in turn
  const AdaptationPoint ap{t, q, qd, data_.Y, data_.xb2, tau};
  st = adaptation_->rate(ap, xa, xa_dot);
  if (st != Status::Ok) return st;
  for (auto& p : projectors_) p->project(theta_hat, q, xa_dot.head(l));

  // the source's own state (psi_hat_dot of eq. 33, observer, filters); eps_dot (eq. 35)
  const VectorCRef theta_hat_dot = xa_dot.head(l);
  const LawPoint lp{t, q, qd, theta_hat, theta_hat_dot, data_.J, data_.xb2, tau, data_.lambda_hat};
  st = source_->derivative(lp, xs, xs_dot);
  zdot[eps_blk_.offset] = law_.epsRate(eps);
  return st;
}

Status PaperController::explainFailure(double Ts, std::string& why) const {
  const FailureCause c = explainPaperFailure(model_, constraint_, params(), last_q_, last_theta_,
                                             last_eps_, data_.rho, data_.xb2.norm(), Ts);
  why = c.what;
  return c.status;
}

std::vector<std::string> PaperController::signalNames() const {
  // the law's columns, then each part's (the paper's log columns are unchanged)
  std::vector<std::string> names = {"eps", "rho", "xb2_norm", "du_norm"};
  for (int i = 0; i < numMultipliers(); ++i) names.push_back("J_xb2_" + std::to_string(i + 1));
  for (auto& s : source_->signalNames()) names.push_back(s);
  for (auto& s : adaptation_->signalNames()) names.push_back(s);
  for (const auto& p : projectors_)
    for (auto& s : p->signalNames()) names.push_back(s);
  return names;
}

void PaperController::signals(VectorRef out) const noexcept {
  const int r = numMultipliers();
  out[0] = data_.eps;
  out[1] = data_.rho;
  out[2] = data_.xb2.norm();
  out[3] = data_.du.norm();
  out.segment(4, r) = data_.Jxb2;
  int k = 4 + r;
  source_->signals(out.segment(k, n_src_signals_));
  k += n_src_signals_;
  adaptation_->signals(out.segment(k, n_adapt_signals_));
  k += n_adapt_signals_;
  for (size_t i = 0; i < projectors_.size(); ++i) {
    projectors_[i]->signals(out.segment(k, n_proj_signals_[i]));
    k += n_proj_signals_[i];
  }
}

}  // namespace apfc

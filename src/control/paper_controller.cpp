#include "apfc/control/paper_controller.hpp"

#include <stdexcept>
#include <string>

#include "apfc/control/paper_controller_failure.hpp"
#include "apfc/core/finite_sum.hpp"
#include "apfc/estimation/taylor_source.hpp"
#include "paper_fixed_path.hpp"

namespace apfc {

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
  setRegressorFree(true);
  setFixedSize(true);
}

void PaperController::setRegressorFree(bool on) {
  // Y itself unformed when no part reads it (the law reads Y^T xb2 only, no projection) and the
  // model forms the products without it (RobotModel::productsWithoutRegressor); another model's
  // default route is the regressor and two gemvs, the regressor route's work with a call more
  data_.products_only = on && model_.productsWithoutRegressor() && !adaptation_->readsRegressor() &&
                        projectors_.empty();
}

bool PaperController::regressorFree() const { return data_.products_only; }

PaperController::~PaperController() = default;

void PaperController::setFixedSize(bool on) {
  fixed_.reset();
  fixed_on_ = false;
  // the paper's parts only: the Taylor source, the gradient law, no projection
  auto* taylor = dynamic_cast<TaylorSource*>(source_.get());
  const auto* gradient = dynamic_cast<const GradientAdaptation*>(adaptation_.get());
  if (!on || !taylor || !gradient || !projectors_.empty() || !law_.fitsFixedSize()) return;
  // the paper's own sizes exactly (p = 2), else bounded
  if (law_.fitsTwoLinkSize() && taylor->stateSize() == 2)
    fixed_ = std::make_unique<FixedPathOf<PaperLawTwoLinkData, 2>>(
        law_, adapt_blk_, source_blk_, eps_blk_, *taylor, *gradient, data_.Gamma);
  else if (taylor->stateSize() <= kMaxRp)
    fixed_ = std::make_unique<FixedPathOf<PaperLawFixedData, kMaxRp>>(
        law_, adapt_blk_, source_blk_, eps_blk_, *taylor, *gradient, data_.Gamma);
  fixed_on_ = fixed_ != nullptr;
}

const Vector& PaperController::lambdaHat() const {
  return fixed_ ? fixed_->lambdaHat() : data_.lambda_hat;
}

const Vector& PaperController::lambdaDesired() const {
  return fixed_ ? fixed_->lambdaDesired() : data_.desired.lambdaD();
}

const Vector& PaperController::actuatorTorque() const {
  return fixed_ ? fixed_->actuatorTorque() : data_.Gamma;
}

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
  if (fixed_) return fixed_->advance(h, zdot.data(), z.data());
  const Block a = adapt_blk_, s = source_blk_;
  adaptation_->advance(h, zdot.segment(a.offset, a.size), z.segment(a.offset, a.size));
  source_->advance(h, zdot.segment(s.offset, s.size), z.segment(s.offset, s.size));
  z[eps_blk_.offset] = law_.advanceEps(h, z[eps_blk_.offset]);
}

namespace {

// each projection's clamp of theta_hat, in turn (out of line: normalize() without projections
// stays a leaf)
[[gnu::noinline]] void clampParameters(const std::vector<std::unique_ptr<ParameterProjector>>& ps,
                                       VectorRef theta_hat) noexcept {
  for (const auto& p : ps) p->clamp(theta_hat);
}

}  // namespace

void PaperController::normalize(VectorRef z) const noexcept {
  z[eps_blk_.offset] = law_.clampEps(z[eps_blk_.offset]);
  if (!projectors_.empty()) clampParameters(projectors_, z.head(numParameters()));
}

Status PaperController::evaluate(double t, const VectorCRef& q, const VectorCRef& qd,
                                 const Reference& ref, const VectorCRef& z, VectorRef tau,
                                 VectorRef zdot) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  // the fixed-size path with its own failure output, else the parts: one tail call either way
  if (fixed_ && pending_ == Status::Ok) return fixed_->evaluate(t, q, qd, ref, z, tau, zdot);
  return evaluateParts(t, q, qd, ref, z, tau, zdot);
}

Status PaperController::evaluateAndAdvance(double t, const VectorCRef& q, const VectorCRef& qd,
                                           const Reference& ref, double h, VectorRef z,
                                           VectorRef tau, VectorRef zdot) noexcept {
  // the fixed-size path (no projections: normalize() is eps's clamp) in one function
  if (fixed_ && pending_ == Status::Ok && projectors_.empty())
    return fixed_->evaluateAndAdvance(t, q, qd, ref, h, z, tau, zdot);
  return Controller::evaluateAndAdvance(t, q, qd, ref, h, z, tau, zdot);
}

Status PaperController::evaluateParts(double t, const VectorCRef& q, const VectorCRef& qd,
                                      const Reference& ref, const VectorCRef& z, VectorRef tau,
                                      VectorRef zdot) noexcept {
  // the parts' torque and rates
  const auto parts = [&]() noexcept -> Status {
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
    const AdaptationPoint ap{
        t, q, qd, data_.Y, data_.xb2, tau, data_.products_only ? &data_.ytx : nullptr};
    st = adaptation_->rate(ap, xa, xa_dot);
    if (st != Status::Ok) return st;
    for (auto& p : projectors_) p->project(theta_hat, q, xa_dot.head(l));

    // the source's own state (psi_hat_dot of eq. 33, observer, filters); eps_dot (eq. 35)
    const VectorCRef theta_hat_dot = xa_dot.head(l);
    const LawPoint lp{t,       q,         qd,  theta_hat,       theta_hat_dot,
                      data_.J, data_.xb2, tau, data_.lambda_hat};
    st = source_->derivative(lp, xs, xs_dot);
    zdot[eps_blk_.offset] = law_.epsRate(eps);
    return st;
  };
  Status st = pending_;
  pending_ = Status::Ok;
  // (with the fixed path here st is the pending trouble: no evaluation)
  if (st == Status::Ok) st = parts();
  // the parts' outputs checked here (the fixed path checks its own)
  if (st == Status::Ok && !allEntriesFinite(tau, zdot)) st = Status::NonFinite;
  if (st != Status::Ok) {
    // a defined output on failure: no torque, no change of state
    tau.setZero();
    zdot.setZero();
    data_.Gamma.setZero();
    if (fixed_) fixed_->actuatorTorque().setZero();
  }
  return st;
}

Status PaperController::explainFailure(double Ts, std::string& why) const {
  const FailureCause c =
      fixed_ ? fixed_->explain(Ts)
             : explainPaperFailure(model_, constraint_, params(), last_q_, last_theta_, last_eps_,
                                   data_.rho, data_.xb2_norm, Ts);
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
  if (fixed_)
    fixed_->lawSignals(r, out);
  else
    lawSignalsOf(data_, r, out);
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

#include "apfc/control/paper_controller.hpp"

#include <stdexcept>
#include <string>

#include "apfc/control/composite_adaptation.hpp"
#include "apfc/control/inertia_floor.hpp"
#include "apfc/control/natural_adaptation_law.hpp"
#include "apfc/control/paper_controller_failure.hpp"
#include "apfc/core/finite_sum.hpp"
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

// The fixed-size path: the law's fixed-size workspace and the parts' gains and scratch at fixed
// maximum sizes (all below 8: products written out inline) or at exact ones, run by the same
// kernels as the dynamic parts (paper_law.hpp, taylorRate, gradientRate).
struct PaperController::FixedPath {
  virtual ~FixedPath() = default;
  // evaluateParts() on the fixed-size workspaces, the parts' kernels called directly
  virtual Status evaluate(const PaperLaw& law, double t, const VectorCRef& q, const VectorCRef& qd,
                          const Reference& ref, const VectorCRef& z, const Block& adapt,
                          const Block& src, const Block& eps, VectorRef tau,
                          VectorRef zdot) noexcept = 0;
  virtual const Vector& lambdaHat() const = 0;
  virtual const Vector& lambdaDesired() const = 0;
  virtual Vector& actuatorTorque() = 0;
  virtual double rho() const = 0;
  virtual double xb2Norm() const = 0;
  virtual void lawSignals(int r, VectorRef out) const noexcept = 0;
};

namespace {

// the law's columns of signals(): eps, rho, |xb2|, |du|, J xb2 (r)
template <class Work>
void lawSignalsOf(const Work& d, int r, VectorRef out) {
  out[0] = d.eps;
  out[1] = d.rho;
  out[2] = d.xb2.norm();
  out[3] = d.du.norm();
  out.segment(4, r) = d.Jxb2;
}

}  // namespace

// Work: the law's workspace; Rp: the bound (or, exact, the size) of r p, the Taylor coefficients
template <class Work, int Rp>
struct PaperController::FixedPathOf final : PaperController::FixedPath {
  template <int R, int C>
  using Mat = typename Work::template Mat<R, C>;
  template <int R>
  using Vec = Eigen::Matrix<double, Work::template kSize<R>, 1, 0, R, 1>;
  static constexpr int kN = Work::VecN::MaxRowsAtCompileTime;
  static constexpr int kR = Work::VecR::MaxRowsAtCompileTime;
  static constexpr int kL = Work::MatNL::MaxColsAtCompileTime;

  FixedPathOf(const PaperLaw& law, TaylorSource& source, const GradientAdaptation& gradient)
      : work(law),
        taylor(source),
        K_f(source.gainKf()),
        Gamma3_inv(source.inverseGamma3()),
        Gamma1_inv(gradient.inverseGamma1()),
        Kfxb2(Vec<kN>::Zero(law.nq())),
        s(Vec<kR>::Zero(law.numMultipliers())),
        wts(Vec<Rp>::Zero(source.stateSize())),
        ytx(Vec<kL>::Zero(law.numParameters())) {}

  Status evaluate(const PaperLaw& law, double t, const VectorCRef& q, const VectorCRef& qd,
                  const Reference& ref, const VectorCRef& z, const Block& adapt, const Block& src,
                  const Block& eps_blk, VectorRef tau, VectorRef zdot) noexcept override {
    const int l = adapt.size;
    const VectorCRef xs = z.segment(src.offset, src.size);
    const VectorCRef theta_hat = z.head(l);
    const double eps = z[eps_blk.offset];
    // lambda_hat = W_lambda psi_hat (eq. 10), then the torque of eq. 30
    Status st = taylor.estimate(t, q, qd, theta_hat, xs, work.a, work.B_tau);
    if (st == Status::Ok) st = law.update(q, qd, ref, theta_hat, eps, false, work, tau);
    if (st != Status::Ok) return st;
    // theta_hat_dot (eq. 31); psi_hat_dot (eq. 33); eps_dot (eq. 35)
    gradientRate(Gamma1_inv, work.Y, work.xb2, ytx, zdot.segment(adapt.offset, l));
    taylorRate(taylor.series(), t, K_f, work.J, work.xb2, Kfxb2, s, wts, Gamma3_inv,
               zdot.segment(src.offset, src.size));
    zdot[eps_blk.offset] = law.epsRate(eps);
    return Status::Ok;
  }
  const Vector& lambdaHat() const override { return work.lambda_hat; }
  const Vector& lambdaDesired() const override { return work.desired.lambdaD(); }
  Vector& actuatorTorque() override { return work.Gamma; }
  double rho() const override { return work.rho; }
  double xb2Norm() const override { return work.xb2.norm(); }
  void lawSignals(int r, VectorRef out) const noexcept override { lawSignalsOf(work, r, out); }

  Work work;
  TaylorSource& taylor;
  Mat<kN, kN> K_f;         // K_f (n x n, eq. 33)
  Mat<Rp, Rp> Gamma3_inv;  // Gamma3^-1 (r p x r p, eq. 33)
  Mat<kL, kL> Gamma1_inv;  // Gamma1^-1 (l x l, eq. 31)
  Vec<kN> Kfxb2;           // K_f xb2 (n)
  Vec<kR> s;               // J K_f xb2 (r)
  Vec<Rp> wts;             // W_lambda^T s (r p)
  Vec<kL> ytx;             // Y^T xb2 (l)
};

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
  setFixedSize(true);
}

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
    fixed_ = std::make_unique<FixedPathOf<PaperLawTwoLinkData, 2>>(law_, *taylor, *gradient);
  else if (taylor->stateSize() <= kMaxRp)
    fixed_ = std::make_unique<FixedPathOf<PaperLawFixedData, kMaxRp>>(law_, *taylor, *gradient);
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
  if (st == Status::Ok)
    st = fixed_ ? evaluateFixed(t, q, qd, ref, z, tau, zdot)
                : evaluateParts(t, q, qd, ref, z, tau, zdot);
  if (st == Status::Ok && !(tau.allFinite() && allFiniteBySum(zdot))) st = Status::NonFinite;
  if (st != Status::Ok) {
    // a defined output on failure: no torque, no change of state
    tau.setZero();
    zdot.setZero();
    data_.Gamma.setZero();
    if (fixed_) fixed_->actuatorTorque().setZero();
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

Status PaperController::evaluateFixed(double t, const VectorCRef& q, const VectorCRef& qd,
                                      const Reference& ref, const VectorCRef& z, VectorRef tau,
                                      VectorRef zdot) noexcept {
  last_q_ = q;
  last_theta_ = z.head(numParameters());
  last_eps_ = z[eps_blk_.offset];
  return fixed_->evaluate(law_, t, q, qd, ref, z, adapt_blk_, source_blk_, eps_blk_, tau, zdot);
}

Status PaperController::explainFailure(double Ts, std::string& why) const {
  const FailureCause c = explainPaperFailure(model_, constraint_, params(), last_q_, last_theta_,
                                             last_eps_, fixed_ ? fixed_->rho() : data_.rho,
                                             fixed_ ? fixed_->xb2Norm() : data_.xb2.norm(), Ts);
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

#include "apfc/control/paper_controller.hpp"

#include <stdexcept>
#include <string>

#include "apfc/control/paper_controller_failure.hpp"
#include "apfc/core/finite_sum.hpp"
#include "apfc/estimation/taylor_source.hpp"
#include "paper_law_update.hpp"

namespace apfc {

// The dynamic-size parts' law (the baseline) is paper_law.cpp's instance, compiled there, not
// instantiated here again from paper_law_update.hpp (whose inlining here would differ); the
// fixed-size path's are instantiated here, inlined into its evaluate.
extern template Status PaperLaw::update(const VectorCRef&, const VectorCRef&, const Reference&,
                                        const VectorCRef&, double, bool, PaperLawData&,
                                        VectorRef) const noexcept;

// The fixed-size path: the law's fixed-size workspace and the parts' gains and scratch at fixed
// maximum sizes (all below 8: products written out inline) or at exact ones, run by the same
// kernels as the dynamic parts (paper_law.hpp, taylorRate, gradientRate).
struct PaperController::FixedPath {
  virtual ~FixedPath() = default;
  // evaluate() on the fixed-size workspaces (the law inlined, the parts' kernels called
  // directly), its failure output included: tau, zdot and the actuator torques zero. tau and zdot
  // by reference: a copy of a Ref just built by the caller, read as one packet, stalls on its two
  // stores.
  virtual Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                          const VectorCRef& z, VectorRef& tau, VectorRef& zdot) noexcept = 0;
  // advance() of the two parts, called on their final types (no virtual call), and of eps
  // (eq. 35), on z's and zdot's storage (no copy of their Refs)
  virtual void advance(double h, const double* zdot, double* z) const noexcept = 0;
  virtual const Vector& lambdaHat() const = 0;
  virtual const Vector& lambdaDesired() const = 0;
  virtual Vector& actuatorTorque() = 0;
  // explainPaperFailure() at the last evaluated state, kept here at the fixed sizes
  virtual FailureCause explain(double Ts) const = 0;
  virtual void lawSignals(int r, VectorRef out) const noexcept = 0;
};

namespace {

// the law's columns of signals(): eps, rho, |xb2|, |du|, J xb2 (r)
template <class Work>
void lawSignalsOf(const Work& d, int r, VectorRef out) {
  out[0] = d.eps;
  out[1] = d.rho;
  out[2] = d.xb2_norm;  // |xb2| of eq. 32, as the law computed it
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
  // r and p at compile time on the exact sizes (else Eigen::Dynamic: the source's own)
  static constexpr int kRx = Work::VecR::SizeAtCompileTime;
  static constexpr int kRpx = Vec<Rp>::SizeAtCompileTime;
  static constexpr int kLx = Vec<kL>::SizeAtCompileTime;
  static constexpr int kPx = kRx > 0 && kRpx > 0 ? kRpx / kRx : Eigen::Dynamic;

  // the law and the blocks of z are the controller's (fixed after its construction); other_gamma
  // the dynamic parts' actuator torque, zeroed with this path's on a failure
  FixedPathOf(const PaperLaw& law, const Block& adapt, const Block& src, const Block& eps,
              TaylorSource& source, const GradientAdaptation& adaptation, Vector& other_gamma)
      : law(law),
        adapt(adapt),
        src(src),
        eps_blk(eps),
        other_gamma(other_gamma),
        work(law),
        taylor(source),
        gradient(adaptation),
        K_f(source.gainKf()),
        Gamma3_inv(source.inverseGamma3()),
        Gamma1_inv(adaptation.inverseGamma1()),
        last_q(Vec<kN>::Zero(law.nq())),
        last_theta(Vec<kL>::Zero(law.numParameters())),
        Kfxb2(Vec<kN>::Zero(law.nq())),
        s(Vec<kR>::Zero(law.numMultipliers())),
        wts(Vec<Rp>::Zero(source.stateSize())),
        ytx(Vec<kL>::Zero(law.numParameters())),
        theta_dot(Vec<kL>::Zero(law.numParameters())),
        psi_dot(Vec<Rp>::Zero(source.stateSize())) {}

  // (flatten: the parts, the law and its terms' fixed-size code inlined into one function)
  [[gnu::flatten]] Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd,
                                   const Reference& ref, const VectorCRef& z, VectorRef& tau,
                                   VectorRef& zdot) noexcept override {
    const Status st = evaluateParts(t, q, qd, ref, z, tau, zdot);
    if (st != Status::Ok) {
      // a defined output on failure (PaperController::evaluate's): no torque, no change of state
      tau.setZero();
      zdot.setZero();
      other_gamma.setZero();
      work.Gamma.setZero();
    }
    return st;
  }
  Status evaluateParts(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                       const VectorCRef& z, VectorRef& tau, VectorRef& zdot) noexcept {
    const int l = adapt.size;
    const double eps = z[eps_blk.offset];
    // the state explain() reads, at the fixed sizes (no resizable copy)
    last_q = q;
    last_theta = z.head(l);
    last_eps = eps;
    // lambda_hat = W_lambda psi_hat (eq. 10), r and p fixed on the exact sizes, then the torque
    // of eq. 30
    taylor.estimateOf<kRx, kPx>(t, z.segment(src.offset, src.size), work.a);
    const Status st = law.update(q, qd, ref, z.head(l), eps, false, work, tau);
    if (st != Status::Ok) return st;
    // theta_hat_dot (eq. 31); psi_hat_dot (eq. 33); eps_dot (eq. 35)
    gradientRate(Gamma1_inv, work.Y, work.xb2, ytx, theta_dot);
    taylorRate(taylor.series(), t, K_f, work.J, work.xb2, Kfxb2, s, wts, Gamma3_inv, psi_dot);
    const double eps_dot = law.epsRate(eps);
    // the outputs checked here, once (checksFiniteOutputs), zdot on its fixed-size parts
    // (tau as the law's fixed-size copy of it, work.tmp_n: the same values, no Ref to read)
    if (!allEntriesFinite(work.tmp_n, theta_dot, psi_dot, eps_dot)) return Status::NonFinite;
    if constexpr (kLx > 0 && kRpx > 0) {
      // each rate in one store, as advance() reads it (scalar stores would not forward to it)
      zdot.segment<kLx>(adapt.offset) = theta_dot;
      zdot.segment<kRpx>(src.offset) = psi_dot;
    } else {
      zdot.segment(adapt.offset, l) = theta_dot;
      zdot.segment(src.offset, src.size) = psi_dot;
    }
    zdot[eps_blk.offset] = eps_dot;
    return Status::Ok;
  }
  void advance(double h, const double* zdot, double* z) const noexcept override {
    const Block& a = adapt;
    const Block& s = src;
    if constexpr (kLx > 0 && kRpx > 0) {
      // on the exact sizes both parts' advance is the interfaces' default, explicit Euler
      // x += h xdot (neither overrides it), written here at compile-time l and r p
      Eigen::Map<Vec<kL>>(z + a.offset) += h * Eigen::Map<const Vec<kL>>(zdot + a.offset);
      Eigen::Map<Vec<Rp>>(z + s.offset) += h * Eigen::Map<const Vec<Rp>>(zdot + s.offset);
    } else {
      using Seg = Eigen::Map<Vector>;
      using ConstSeg = Eigen::Map<const Vector>;
      gradient.advance(h, ConstSeg(zdot + a.offset, a.size), Seg(z + a.offset, a.size));
      taylor.advance(h, ConstSeg(zdot + s.offset, s.size), Seg(z + s.offset, s.size));
    }
    z[eps_blk.offset] = law.advanceEps(h, z[eps_blk.offset]);
  }
  const Vector& lambdaHat() const override { return work.lambda_hat; }
  const Vector& lambdaDesired() const override { return work.desired.lambdaD(); }
  Vector& actuatorTorque() override { return work.Gamma; }
  FailureCause explain(double Ts) const override {
    return explainPaperFailure(law.model(), law.constraint(), law.params(), last_q, last_theta,
                               last_eps, work.rho, work.xb2_norm, Ts);
  }
  void lawSignals(int r, VectorRef out) const noexcept override { lawSignalsOf(work, r, out); }

  const PaperLaw& law;
  const Block adapt, src, eps_blk;  // z = [theta_hat; psi_hat; eps]
  Vector& other_gamma;
  Work work;
  TaylorSource& taylor;
  const GradientAdaptation& gradient;
  Mat<kN, kN> K_f;         // K_f (n x n, eq. 33)
  Mat<Rp, Rp> Gamma3_inv;  // Gamma3^-1 (r p x r p, eq. 33)
  Mat<kL, kL> Gamma1_inv;  // Gamma1^-1 (l x l, eq. 31)
  Vec<kN> last_q;          // the last evaluated q (n), theta_hat (l) and eps, for explain()
  Vec<kL> last_theta;
  double last_eps = 0.0;
  Vec<kN> Kfxb2;      // K_f xb2 (n)
  Vec<kR> s;          // J K_f xb2 (r)
  Vec<Rp> wts;        // W_lambda^T s (r p)
  Vec<kL> ytx;        // Y^T xb2 (l)
  Vec<kL> theta_dot;  // theta_hat_dot (l, eq. 31)
  Vec<Rp> psi_dot;    // psi_hat_dot (r p, eq. 33)
};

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
  // the fixed-size path with its own failure output (one call)
  if (fixed_ && pending_ == Status::Ok) return fixed_->evaluate(t, q, qd, ref, z, tau, zdot);
  Status st = pending_;
  pending_ = Status::Ok;
  // (with the fixed path here st is the pending trouble: no evaluation)
  if (st == Status::Ok) st = evaluateParts(t, q, qd, ref, z, tau, zdot);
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

// The paper controller's fixed-size path (PaperController::setFixedSize, paper_controller.hpp):
// the law on its fixed-size workspace, inlined (paper_law_update.hpp), and the paper's parts (the
// Taylor source, the gradient law) run by their kernels at fixed sizes. Private to
// paper_controller.cpp.
#pragma once

#include "apfc/control/paper_controller.hpp"
#include "apfc/control/paper_controller_failure.hpp"
#include "apfc/core/finite_sum.hpp"
#include "apfc/estimation/taylor_source.hpp"
#include "paper_law_update.hpp"

namespace apfc {

// The dynamic-size parts' law (the baseline) is paper_law.cpp's instance, compiled there, not
// instantiated again from paper_law_update.hpp where this file is included (its inlining there
// would differ); the fixed-size path's are instantiated there, inlined into its evaluate.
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
  // evaluate(), then on Ok advance() and normalize() (eps's clamp, eq. 35; the fixed path has no
  // projections), inlined into one function: PaperController::evaluateAndAdvance
  virtual Status evaluateAndAdvance(double t, const VectorCRef& q, const VectorCRef& qd,
                                    const Reference& ref, double h, VectorRef& z, VectorRef& tau,
                                    VectorRef& zdot) noexcept = 0;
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

// the law's columns of signals(): eps, rho, |xb2|, |du|, J xb2 (r); both paths'
template <class Work>
void lawSignalsOf(const Work& d, int r, VectorRef out) {
  out[0] = d.eps;
  out[1] = d.rho;
  out[2] = d.xb2_norm;  // |xb2| of eq. 32, as the law computed it
  out[3] = d.du.norm();
  out.segment(4, r) = d.Jxb2;
}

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
    if (st != Status::Ok) clearOutputs(tau, zdot);
    return st;
  }
  [[gnu::flatten]] Status evaluateAndAdvance(double t, const VectorCRef& q, const VectorCRef& qd,
                                             const Reference& ref, double h, VectorRef& z,
                                             VectorRef& tau, VectorRef& zdot) noexcept override {
    const Status st = evaluateParts(t, q, qd, ref, z, tau, zdot);
    if (st != Status::Ok) {
      clearOutputs(tau, zdot);
      return st;
    }
    FixedPathOf::advance(h, zdot.data(), z.data());
    z[eps_blk.offset] = law.clampEps(z[eps_blk.offset]);  // normalize()
    return st;
  }
  // a defined output on failure (PaperController::evaluate's): no torque, no change of state
  void clearOutputs(VectorRef& tau, VectorRef& zdot) noexcept {
    tau.setZero();
    zdot.setZero();
    other_gamma.setZero();
    work.Gamma.setZero();
  }
  // Z: z as the caller holds it (a const Ref, or the sampled update's Ref: no copy of it)
  template <class Z>
  Status evaluateParts(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                       const Z& z, VectorRef& tau, VectorRef& zdot) noexcept {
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
    if (!ratesFinite(eps_dot)) return Status::NonFinite;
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
  // allEntriesFinite(tau, theta_dot, psi_dot, eps_dot) (finite_sum.hpp); on the exact sizes, n,
  // l and r p all 2, the three vectors' x - x summed as packets before the one horizontal sum
  // (each addend 0 or NaN: any order gives the same answer)
  bool ratesFinite(double eps_dot) const noexcept {
    constexpr int kNx = Work::VecN::SizeAtCompileTime;
    if constexpr (kNx > 0 && kNx == kLx && kNx == kRpx) {
      const auto sum = (work.tmp_n - work.tmp_n) + (theta_dot - theta_dot) + (psi_dot - psi_dot);
      return sum.sum() + (eps_dot - eps_dot) == 0.0;
    } else {
      return allEntriesFinite(work.tmp_n, theta_dot, psi_dot, eps_dot);
    }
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

}  // namespace apfc

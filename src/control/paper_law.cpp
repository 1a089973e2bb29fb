#include "apfc/control/paper_law.hpp"

#include <cmath>
#include <stdexcept>

#include "gemv_order.hpp"

namespace apfc {

namespace {

// reciprocal condition below which the loop matrix I + B_tau Y2 counts as singular (from the LU
// diagonal: Eigen's rcond() allocates for r > 1)
constexpr double kMinLoopRcond = 1e-12;

// a Vector sized once (the workspace's outputs read through const Vector&) written at the
// workspace's compile-time size V: no resize check, the entries stored as the source's packets
template <class V, class Src>
void storeSized(Vector& dst, const Src& src) noexcept {
  Eigen::Map<V>(dst.data(), src.size()) = src;
}

}  // namespace

PaperLaw::PaperLaw(const RobotModel& model, const HolonomicConstraint& constraint,
                   const PaperControllerParams& params)
    : model_(model),
      constraint_(constraint),
      prm_(params),
      n_(model.nq()),
      r_(constraint.dim()),
      l_(model.numParameters()) {
  if (constraint.nq() != n_)
    throw std::invalid_argument("constraint and model disagree on the number of joints");
  prm_.validate(n_, r_, l_);
  IpKf_ = Matrix::Identity(n_, n_) + prm_.K_f;
  B_identity_ = prm_.B.isIdentity(0.0);
  auto diagonal = [](const Matrix& A) {
    return (A - Matrix(A.diagonal().asDiagonal())).isZero(0.0);
  };
  diagonal_gains_ = diagonal(prm_.P) && diagonal(prm_.K_v) && diagonal(prm_.K_f);
  P_d_ = prm_.P.diagonal();
  Kv_d_ = prm_.K_v.diagonal();
  Kf_d_ = prm_.K_f.diagonal();
  IpKf_d_ = IpKf_.diagonal();
  B_lu_.compute(prm_.B);
}

namespace {

// the fixed-size path's terms (law_terms.hpp); none for the dynamic sizes, which call the model
// and the constraint (the baseline)
template <class Work>
std::unique_ptr<LawTerms<Work>> lawTerms(const RobotModel& model,
                                         const HolonomicConstraint& constraint) {
  if constexpr (Work::kDynamic)
    return nullptr;
  else
    return makeLawTerms<Work>(model, constraint);
}

}  // namespace

// the factorisations are constructed sized in place: assigning a sized-but-not-computed Eigen
// solver would copy its uninitialised info field
template <int MaxN, int MaxR, int MaxL, bool Exact>
PaperLawWork<MaxN, MaxR, MaxL, Exact>::PaperLawWork(const PaperLaw& law)
    : rdata(law.model_.createData()),
      cdata(law.constraint_.createData()),
      terms(lawTerms<PaperLawWork>(law.model_, law.constraint_)),
      xb1(VecN::Zero(law.n_)),
      xb2(VecN::Zero(law.n_)),
      qr_d(VecN::Zero(law.n_)),
      qr_dd(VecN::Zero(law.n_)),
      tmp_n(VecN::Zero(law.n_)),
      du(VecN::Zero(law.n_)),
      Y(MatNL::Zero(law.n_, law.l_)),
      J(MatRN::Zero(law.r_, law.n_)),
      Y2(MatNR::Zero(law.n_, law.r_)),
      Y2tY2(MatRR::Zero(law.r_, law.r_)),
      a(VecR::Zero(law.r_)),
      B_tau(MatRN::Zero(law.r_, law.n_)),
      loop(MatRR::Zero(law.r_, law.r_)),
      loop_lu(law.r_),
      dlambda(VecR::Zero(law.r_)),
      lambda_hat(Vector::Zero(law.r_)),
      Jxb2(VecR::Zero(law.r_)),
      Gamma(Vector::Zero(law.n_)),
      desired(law.n_, law.r_, law.constraint_.sensorDim()),
      eig(law.r_) {
  if (!kDynamic && !law.fitsFixedSize())
    throw std::invalid_argument("the paper law's sizes exceed its fixed-size workspace");
  if (Exact && (law.n_ != MaxN || law.r_ != MaxR || law.l_ != MaxL))
    throw std::invalid_argument("the paper law's sizes differ from its exact-size workspace");
}

template <class Work>
Status PaperLaw::update(const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                        const VectorCRef& theta_hat, double eps, bool torque_dependent, Work& d,
                        VectorRef tau) const noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  d.eps = eps;
  // tau is written once, at the end; each failure below zeroes it (a setZero() of the Ref here
  // would call memset every sample)

  // tracking errors (eq. 24) and the reference velocity/acceleration of eq. 26
  d.xb1 = q - ref.q;
  d.xb2 = qd - ref.qd;
  d.tmp_n = qd - ref.qd;
  d.qr_d = ref.qd;
  d.qr_dd = ref.qdd;
  if (diagonal_gains_) {
    d.xb2.array() += P_d_.array() * d.xb1.array();
    d.qr_d.array() -= P_d_.array() * d.xb1.array();
    d.qr_dd.array() -= P_d_.array() * d.tmp_n.array();
  } else {
    d.xb2.noalias() += prm_.P * d.xb1;
    d.qr_d.noalias() -= prm_.P * d.xb1;
    d.qr_dd.noalias() -= prm_.P * d.tmp_n;
  }
  d.xb2_norm = d.xb2.norm();  // |xb2| of eq. 32

  // the regressor Y(q, qd, qr_d, qr_dd) (eq. 26) and J: the fixed sizes in one call
  if constexpr (Work::kDynamic) {
    model_.regressor(q, qd, d.qr_d, d.qr_dd, *d.rdata, d.Y);
    constraint_.jacobian(q, *d.cdata, d.J);
  } else {
    d.terms->evaluate(q, qd, d);
  }
  // -Y1 theta_hat = Y theta_hat (eq. 26); the dynamic sizes at the iiwa's n = 7 by the product of
  // gemv_order.hpp (the gemv kernel's sums in its order: the same bits, no dispatch)
  if (Work::kDynamic && n_ == 7)
    detail::productPlain<7>(l_, d.Y.data(), theta_hat.data(), d.tmp_n.data());
  else
    d.tmp_n.noalias() = d.Y * theta_hat;

  // Y2 = K_f J^T (eq. 27); -Y2 lambda_hat at the torque-free part a of the estimate (eq. 30)
  if (diagonal_gains_)
    d.Y2 = Kf_d_.asDiagonal() * d.J.transpose();
  else
    d.Y2.noalias() = prm_.K_f * d.J.transpose();
  d.tmp_n.noalias() -= d.Y2 * d.a;

  // desired force f_d (eq. 37): + (I + K_f) f_d; - K_v xb2 (eq. 30)
  if (const Status s = d.desired.evaluate(constraint_, *d.cdata, q, d.J, ref); s != Status::Ok) {
    tau.setZero();
    return s;
  }
  if (diagonal_gains_) {
    d.tmp_n.array() += IpKf_d_.array() * d.desired.fD().array();
    d.tmp_n.array() -= Kv_d_.array() * d.xb2.array();
  } else {
    d.tmp_n.noalias() += IpKf_ * d.desired.fD();
    d.tmp_n.noalias() -= prm_.K_v * d.xb2;
  }

  // robust term (eq. 32, 34): rho = rho_lambda |Y2| + rho_f + eta
  double y2norm;
  if (r_ == 1) {
    y2norm = d.Y2.norm();
  } else {
    d.Y2tY2.noalias() = d.Y2.transpose() * d.Y2;
    d.eig.compute(d.Y2tY2, Eigen::EigenvaluesOnly);
    y2norm = std::sqrt(std::max(0.0, d.eig.eigenvalues().maxCoeff()));
  }
  d.rho = prm_.rho_lambda * y2norm + prm_.rho_f + prm_.eta;
  const double denom = d.rho * d.xb2_norm + eps * eps;
  if (denom > 0.0)
    d.du = (-d.rho * d.rho / denom) * d.xb2;
  else
    d.du.setZero();
  d.tmp_n += d.du;

  // the algebraic loop of a torque-dependent estimate: with u the torque at lambda_hat = a,
  // (I + B_tau Y2) (lambda_hat - a) = B_tau u, tau = u - Y2 (lambda_hat - a)
  if (torque_dependent) {
    d.loop.setIdentity();
    d.loop.noalias() += d.B_tau * d.Y2;
    d.loop_lu.compute(d.loop);
    const auto piv = d.loop_lu.matrixLU().diagonal().cwiseAbs();
    if (!(piv.minCoeff() > kMinLoopRcond * piv.maxCoeff())) {
      tau.setZero();
      return Status::SingularConstraint;
    }
    d.dlambda.noalias() = d.B_tau * d.tmp_n;
    d.lambda_hat = d.loop_lu.solve(d.dlambda);  // lambda_hat - a
    d.tmp_n.noalias() -= d.Y2 * d.lambda_hat;
    d.lambda_hat += d.a;
  } else {
    storeSized<typename Work::VecR>(d.lambda_hat, d.a);
  }
  d.Jxb2.noalias() = d.J * d.xb2;

  // actuator torques Gamma = B^-1 tau (eq. 15)
  if (B_identity_)
    storeSized<typename Work::VecN>(d.Gamma, d.tmp_n);
  else
    d.Gamma = B_lu_.solve(d.tmp_n);
  tau = d.tmp_n;
  return Status::Ok;
}

void PaperLaw::newStep(double h) const noexcept {
  exp_h_ = h;
  exp_factor_ = std::exp(-h / prm_.k_eps);
}

template struct PaperLawWork<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>;
template struct PaperLawWork<7, 3, 7>;
template struct PaperLawWork<2, 1, 2, true>;
template Status PaperLaw::update(const VectorCRef&, const VectorCRef&, const Reference&,
                                 const VectorCRef&, double, bool, PaperLawData&,
                                 VectorRef) const noexcept;
template Status PaperLaw::update(const VectorCRef&, const VectorCRef&, const Reference&,
                                 const VectorCRef&, double, bool, PaperLawFixedData&,
                                 VectorRef) const noexcept;
template Status PaperLaw::update(const VectorCRef&, const VectorCRef&, const Reference&,
                                 const VectorCRef&, double, bool, PaperLawTwoLinkData&,
                                 VectorRef) const noexcept;

}  // namespace apfc

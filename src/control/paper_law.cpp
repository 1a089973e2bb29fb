#include "apfc/control/paper_law.hpp"

#include <cmath>
#include <stdexcept>

#include "paper_law_update.hpp"

namespace apfc {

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
      ytx(Vector::Zero(law.l_)),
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

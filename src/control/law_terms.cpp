#include "apfc/control/law_terms.hpp"

#include <cmath>

#include "apfc/constraint/worktable.hpp"
#include "apfc/control/paper_law.hpp"
#include "apfc/model/two_link.hpp"

namespace apfc {

namespace {

// RobotModel::regressor and HolonomicConstraint::jacobian, each through its virtual call
template <class Work>
class GenericTerms final : public LawTerms<Work> {
 public:
  GenericTerms(const RobotModel& model, const HolonomicConstraint& constraint)
      : model_(model), constraint_(constraint) {}
  void evaluate(const VectorCRef& q, const VectorCRef& qd, Work& d) const noexcept override {
    model_.regressor(q, qd, d.qr_d, d.qr_dd, *d.rdata, d.Y);
    constraint_.jacobian(q, *d.cdata, d.J);
  }

 private:
  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
};

// the two-link arm on the worktable: the sines and cosines once, then its regressor (eq. 26, 60)
// and the table's Jacobian (eq. 63) by the operations of their virtual calls
template <class Work>
class TwoLinkTableTerms final : public LawTerms<Work> {
 public:
  TwoLinkTableTerms(const TwoLinkModel& model, const PlanarWorktable& table)
      : model_(model), table_(table) {}
  [[gnu::flatten]] void evaluate(const VectorCRef& q, const VectorCRef& qd,
                                 Work& d) const noexcept override {
    TwoLinkAngles an;
    an.c1 = std::cos(q[0]);
    an.c12 = std::cos(q[0] + q[1]);
    an.c2 = std::cos(q[1]);
    an.s2 = std::sin(q[1]);
    // J first: the law's longest chain (|Y2|, rho, du) starts from it
    table_.jacobian2(an.c1, an.c12, d.J);
    model_.regressorAt(an, qd, d.qr_d, d.qr_dd, d.Y);
  }

 private:
  const TwoLinkModel& model_;
  const PlanarWorktable& table_;
};

}  // namespace

template <class Work>
std::unique_ptr<LawTerms<Work>> makeLawTerms(const RobotModel& model,
                                             const HolonomicConstraint& constraint) {
  const auto* arm = dynamic_cast<const TwoLinkModel*>(&model);
  const auto* table = dynamic_cast<const PlanarWorktable*>(&constraint);
  if (arm && table && table->nq() == 2)
    return std::make_unique<TwoLinkTableTerms<Work>>(*arm, *table);
  return std::make_unique<GenericTerms<Work>>(model, constraint);
}

template std::unique_ptr<LawTerms<PaperLawFixedData>> makeLawTerms(const RobotModel&,
                                                                   const HolonomicConstraint&);
template std::unique_ptr<LawTerms<PaperLawTwoLinkData>> makeLawTerms(const RobotModel&,
                                                                     const HolonomicConstraint&);

}  // namespace apfc

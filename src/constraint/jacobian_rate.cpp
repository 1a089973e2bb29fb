#include "apfc/constraint/jacobian_rate.hpp"

namespace apfc {

void jacobianRate(const HolonomicConstraint& c, const VectorCRef& q, const VectorCRef& qd,
                  ConstraintData& data, MatrixRef Jd, VectorRef v, VectorRef hp, VectorRef hm) {
  if (const auto* direct = dynamic_cast<const JacobianRate*>(&c))
    if (direct->directJacobianRate(q, qd, data, Jd)) return;
  jacobianRateByPolarization(c, q, qd, data, Jd, v, hp, hm);
}

void jacobianRateByPolarization(const HolonomicConstraint& c, const VectorCRef& q,
                                const VectorCRef& qd, ConstraintData& data, MatrixRef Jd,
                                VectorRef v, VectorRef hp, VectorRef hm) {
  const double s = 1.0 + qd.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < qd.size(); ++j) {
    v = qd;
    v[j] += s;
    c.jdotQd(q, v, data, hp);
    v[j] -= 2.0 * s;
    c.jdotQd(q, v, data, hm);
    Jd.col(j) = (hp - hm) / (4.0 * s);
  }
}

}  // namespace apfc

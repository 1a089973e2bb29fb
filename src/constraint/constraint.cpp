#include "apfc/constraint/constraint.hpp"

namespace apfc {

void HolonomicConstraint::sensorJacobian(const VectorCRef&, ConstraintData&, MatrixRef Js) const {
  Js.setZero();
}

}  // namespace apfc

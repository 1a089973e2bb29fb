#include "apfc/control/desired_force.hpp"

#include "apfc/control/paper_law.hpp"

namespace apfc {

DesiredForce::DesiredForce(int n, int r, int sensor_dim)
    : Js_(Matrix::Zero(sensor_dim, n)),
      JJt_(Matrix::Zero(r, r)),
      JJt_llt_(r),
      f_d_(Vector::Zero(n)),
      lambda_d_(Vector::Zero(r)) {}

template <class MJ>
Status DesiredForce::evaluateCartesian(const HolonomicConstraint& constraint, ConstraintData& data,
                                       const VectorCRef& q, const MJ& J,
                                       const Reference& ref) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  // f_d = J_s^T F_sd and its normal component lambda_d = (J J^T)^-1 J f_d
  constraint.sensorJacobian(q, data, Js_);
  f_d_.noalias() = Js_.transpose() * ref.F_sd;
  JJt_.noalias() = J * J.transpose();
  JJt_llt_.compute(JJt_);
  if (JJt_llt_.info() != Eigen::Success) return Status::SingularConstraint;
  lambda_d_.noalias() = J * f_d_;
  JJt_llt_.solveInPlace(lambda_d_);
  return Status::Ok;
}

template Status DesiredForce::evaluateCartesian(const HolonomicConstraint&, ConstraintData&,
                                                const VectorCRef&, const Matrix&,
                                                const Reference&) noexcept;
template Status DesiredForce::evaluateCartesian(const HolonomicConstraint&, ConstraintData&,
                                                const VectorCRef&, const PaperLawFixedData::MatRN&,
                                                const Reference&) noexcept;
template Status DesiredForce::evaluateCartesian(const HolonomicConstraint&, ConstraintData&,
                                                const VectorCRef&,
                                                const PaperLawTwoLinkData::MatRN&,
                                                const Reference&) noexcept;

}  // namespace apfc

// The desired contact force of eq. 37 at the current configuration, shared by every controller:
//
//   lambda_d given:          f_d = J^T(q) lambda_d                                  (eq. 37)
//   F_sd given (Remark 1):   f_d = J_s^T(q) F_sd,  lambda_d = (J J^T)^-1 J f_d
//
// lambda_d (r) are the multipliers the set-point stands for (the component of f_d along the
// constraint normals), f_d (n) the joint force. Sized once; evaluate() is real-time safe.
#pragma once

#include <Eigen/Cholesky>

#include "apfc/constraint/constraint.hpp"
#include "apfc/core/types.hpp"
#include "apfc/trajectory/reference.hpp"

namespace apfc {

class DesiredForce {
 public:
  // n joints, r constraints, the constraint's sensor dimension (J_s is sensor_dim x n).
  DesiredForce(int n, int r, int sensor_dim);

  // At q with the constraint Jacobian J (r x n) already evaluated there. Fails with
  // SingularConstraint if J J^T is singular (Cartesian set-point only). Real-time safe.
  // The multipliers' set-point here (inlined into the law), the Cartesian one out of line,
  // instantiated for a Matrix J and the paper law's fixed-size ones (PaperLawFixedData::MatRN,
  // PaperLawTwoLinkData::MatRN).
  template <class MJ>
  Status evaluate(const HolonomicConstraint& constraint, ConstraintData& data, const VectorCRef& q,
                  const MJ& J, const Reference& ref) noexcept {
    if (ref.cartesian_force) return evaluateCartesian(constraint, data, q, J, ref);
    // f_d = J^T lambda_d (eq. 37); on a J of compile-time size r x n the two stores at those
    // sizes (no resize check; the product's operations are the same)
    constexpr int R = MJ::RowsAtCompileTime, N = MJ::ColsAtCompileTime;
    if constexpr (R > 0 && N > 0) {
      using VecR = Eigen::Matrix<double, R, 1>;
      Eigen::Map<VecR>(lambda_d_.data()) = Eigen::Map<const VecR>(ref.lambda_d.data());
      Eigen::Map<Eigen::Matrix<double, N, 1>>(f_d_.data()).noalias() =
          J.transpose() * Eigen::Map<const VecR>(lambda_d_.data());
    } else {
      lambda_d_ = ref.lambda_d;
      f_d_.noalias() = J.transpose() * lambda_d_;
    }
    return Status::Ok;
  }

  const Vector& lambdaD() const { return lambda_d_; }  // (r)
  const Vector& fD() const { return f_d_; }            // (n)

 private:
  // f_d = J_s^T F_sd and lambda_d = (J J^T)^-1 J f_d (Remark 1)
  template <class MJ>
  Status evaluateCartesian(const HolonomicConstraint& constraint, ConstraintData& data,
                           const VectorCRef& q, const MJ& J, const Reference& ref) noexcept;

  Matrix Js_, JJt_;
  Eigen::LLT<Matrix> JJt_llt_;
  Vector f_d_, lambda_d_;
};

}  // namespace apfc

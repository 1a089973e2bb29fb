// The inertia floor: projection of the parameter rate onto the convex set
// {theta: lambda_min(M(theta, q)) >= delta} (Ioannou and Sun 1996, 8.5), so that the model
// multiplier and the observer never meet an indefinite M_hat (docs/sensorless.md).
//
// With v the unit eigenvector of lambda_min(M_hat) and g = d lambda_min / d theta = (M(.) v)^T v,
// M(theta) v = (Y(q, 0, 0, v) - Y(q, 0, 0, 0)) theta, below the floor the rate along Gamma1^-1 g
// is raised so that g^T theta_hat_dot >= k_r (delta - lambda_min), k_r = 100 1/s: the part of the
// rate that lowers lambda_min goes and what the motion of q took is restored at rate k_r. Both
// move theta_hat towards the truth when the truth is above the floor.
//
// Above the floor (M_hat - delta I has a Cholesky factor) the call costs M_hat and that test; the
// eigen-solve runs below it only. v comes from inverse iteration on M_hat - mu I (mu just below
// lambda_min), warm-started from the previous call's v; reset() restarts it from (1, ..., 1) /
// sqrt(n). If the shifted Cholesky fails the warm start is restarted too and the rate is left
// unchanged for that call.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>

#include "apfc/control/parameter_projector.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

class InertiaFloor final : public ParameterProjector {
 public:
  // model must outlive the projector; delta [kg m^2] > 0; Gamma1 (l x l) SPD, the law's metric.
  InertiaFloor(const RobotModel& model, double delta, const Matrix& Gamma1);

  void reset() noexcept override;
  void project(const VectorCRef& theta_hat, const VectorCRef& q,
               VectorRef theta_hat_dot) noexcept override;
  // mhat_min: the last call's lambda_min(M_hat) [kg m^2].
  std::vector<std::string> signalNames() const override { return {"mhat_min"}; }
  // (computed when read if the last call found M_hat above the floor by its Cholesky test)
  void signals(VectorRef out) const noexcept override;

 private:
  const RobotModel& model_;
  int n_;
  double delta_;
  Matrix Gamma1_inv_;
  std::unique_ptr<RobotData> rdata_;
  Matrix Mhat_, Mshift_;  // M_hat and M_hat - mu I (n x n)
  Matrix Mv_, Yz_;        // M(.) v as a regressor, Y(q, 0, 0, 0) (n x l)
  Vector vmin_, zero_n_;  // eigenvector of lambda_min (warm start), zero (n)
  Vector gmin_, Ginv_g_;  // g and Gamma1^-1 g (l)
  mutable Eigen::SelfAdjointEigenSolver<Matrix> Meig_;
  Eigen::LLT<Matrix> Mshift_llt_;
  mutable double mhat_min_ = 0.0;
  mutable bool min_stale_ = false;
};

}  // namespace apfc

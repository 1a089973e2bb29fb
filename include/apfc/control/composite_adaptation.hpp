// The composite parameter law (adaptation.hpp, Slotine and Li 1989): the gradient law's tracking
// term plus the tangent-space prediction error e = Y_f theta_hat - tau_f,
//   theta_hat_dot = -Gamma1^-1 (Y^T xb2 + k_e Y_f^T e),
// with Y_f, tau_f from the TangentPredictionFilter. Block x = [theta_hat (l); Psi (n l); tau_f (n)];
// the filters advance exactly for a held input. With params.least_squares the prediction-error
// term is normalised per direction (composite_metric.hpp): theta_hat_dot = -Gamma1^-1 Y^T xb2 -
// lambda_f P Y_f^T e, P^-1 = G_bar + rho D_e, D_e = lambda_f Gamma1 / k_e; with
// params.normalisation > 0 its prediction error is e / m^2 (prediction_normalisation.hpp).
//
// Identifiability record (diagnostic, not state): Gram = integral Y_f^T Y_f dt (l x l),
// accumulated by the rectangle rule on a 10 ms grid of the evaluations (O(n l^2) once per grid
// step, not per sample), its summary (sigma_min, rank, an l x l eigen-solve) refreshed every 0.1 s
// of records when the log reads the signals, outside the controller's update.
#pragma once

#include <memory>

#include "apfc/control/composite_gate.hpp"
#include "apfc/control/composite_metric.hpp"
#include "apfc/control/parameter_adaptation.hpp"
#include "apfc/control/prediction_normalisation.hpp"

namespace apfc {

class CompositeAdaptation final : public ParameterAdaptation {
 public:
  // model and constraint must outlive the law.
  CompositeAdaptation(const RobotModel& model, const HolonomicConstraint& constraint,
                      const Vector& theta_hat0, const Matrix& Gamma1,
                      const CompositeAdaptationParams& params);

  int numParameters() const override { return l_; }
  int stateSize() const override { return l_ + tpf_.stateSize(); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status rate(const AdaptationPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  void advance(double h, const VectorCRef& xdot, VectorRef x) const noexcept override;
  // pe_norm, id_sigma_min, id_rank.
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;
  Identifiability identifiability() const override { return apfc::identifiability(gram_); }

 private:
  // gram += dt Y_f^T Y_f on the record grid
  void record(double t) noexcept;
  // its summary (id_sigma_min, id_rank) when 0.1 s of records have passed since the last one
  void summarise() const noexcept;

  int n_, l_;
  Vector theta_hat0_;
  Matrix Gamma1_inv_;
  Vector Gamma1_inv_diag_;  // its diagonal, applied alone when it is diagonal_
  bool diagonal_ = false;
  CompositeAdaptationParams prm_;
  TangentPredictionFilter tpf_;
  Matrix Yf_;                                      // filtered regressor (n x l)
  Vector tf_, pe_;                                 // tau_f, prediction error (n)
  Vector ytx_, tmp_l_;                             // (l)
  Matrix gram_;                                    // identifiability record (l x l)
  std::unique_ptr<CompositeMetric> metric_;        // the least-squares metric (least_squares)
  Matrix De_;                                      // its plain-law metric lambda_f Gamma1 / k_e
  std::unique_ptr<PredictionNormalisation> norm_;  // e / m^2 (normalisation > 0)
  std::unique_ptr<CompositeGate> gate_;            // the tracking-error gate (gate > 0)
  double t_rec_ = 0.0;                             // time of the last record
  mutable double t_id_ = 0.0;                      // record time of the last summary
  mutable double id_sigma_min_ = 0.0, id_rank_ = 0.0;
  mutable Eigen::SelfAdjointEigenSolver<Matrix> gram_eig_;
};

}  // namespace apfc

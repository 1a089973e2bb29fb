// The paper's adaptive position/force controller without a force sensor (eq. 24-35), composed of
// parts (docs/architecture.md):
//
//   PaperLaw             eq. 24-35: the torque for a given multiplier estimate   (paper_law.hpp)
//   MultiplierSource     the estimate lambda_hat = a + B_tau tau: Taylor series (the paper),
//                        model multiplier (current, held or filtered torque), momentum observer,
//                        force sensor, blend                   (estimation/multiplier_source.hpp)
//   ParameterAdaptation  theta_hat: gradient (eq. 31, the paper) or composite
//                                                                   (parameter_adaptation.hpp)
//   ParameterProjector   stacked projections of the rate: inertia floor, box
//                                                                     (parameter_projector.hpp)
//
// The parts are chosen from PaperControllerParams (estimator, adaptation, inertia_floor,
// theta_min/theta_max; docs/sensorless.md) and the state z is laid out by their declared sizes:
//   z = [adaptation block (theta_hat (l) first); source block; eps]
// (the paper: [theta_hat (l); psi_hat (r p); eps]).
//
// Aim (Theorem 1): q -> q_d, qd -> qd_d, and |f - f_d| bounded by rho_f / |I + K_f| (eq. 42),
// provided K_v and P have smallest eigenvalues above 1/2 (eq. 46).
//
// evaluate() is real-time safe; on any failure it returns the cause and sets tau (and zdot) to
// zero.
#pragma once

#include <memory>
#include <vector>

#include "apfc/control/controller.hpp"
#include "apfc/control/paper_law.hpp"
#include "apfc/control/parameter_adaptation.hpp"
#include "apfc/control/parameter_projector.hpp"
#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

class PaperController final : public Controller {
 public:
  // The model evaluates the controller's estimated dynamics; the constraint gives J and J_s.
  // Both must outlive the controller. Validates params (throws std::invalid_argument).
  PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                  const PaperControllerParams& params);
  // The same law with a multiplier source of the caller's (params.estimator is then unused): the
  // place for a new estimator, or for a test's oracle.
  PaperController(const RobotModel& model, const HolonomicConstraint& constraint,
                  const PaperControllerParams& params, std::unique_ptr<MultiplierSource> source);
  ~PaperController() override;

  int nq() const override { return law_.nq(); }
  int numMultipliers() const override { return law_.numMultipliers(); }
  int numParameters() const override { return law_.numParameters(); }
  int stateSize() const override { return nz_; }
  void initialState(double t0, VectorRef z) override;
  // The joint state the run starts from, used by initialState() for the momentum observer
  // (s0 = M_hat(q0) qd0) and the composite filters (Psi(0)); without it a start from rest is
  // assumed (the paper's scenario starts from rest). Configuration time; may throw.
  void setInitialJointState(const Vector& q0, const Vector& qd0);

  Status evaluate(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                  const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept override;

  // The source's next event (a Taylor interval; infinity for the others).
  double nextEventTime() const override { return source_->nextEventTime(); }
  void applyEvent(VectorRef z) noexcept override;
  void advance(double h, const VectorCRef& zdot, VectorRef z) const noexcept override;
  void normalize(VectorRef z) const noexcept override;
  // the fixed-size path's evaluate, advance and normalize as one function; else the three calls
  Status evaluateAndAdvance(double t, const VectorCRef& q, const VectorCRef& qd,
                            const Reference& ref, double h, VectorRef z, VectorRef tau,
                            VectorRef zdot) noexcept override;
  // evaluate() fails with NonFinite on a non-finite tau or zdot.
  bool checksFiniteOutputs() const override { return true; }
  // The measured source: lambda_meas (r) for the next evaluate(); a reading of the wrong size is
  // dropped and the next evaluate() fails (NonFinite; tau zero). Real-time safe.
  bool usesForceMeasurement() const override { return source_->usesForceMeasurement(); }
  void setForceMeasurement(const VectorCRef& lambda_meas) noexcept override;

  const Vector& lambdaHat() const override;
  const Vector& lambdaDesired() const override;
  void thetaHat(const VectorCRef& z, VectorRef theta_hat) const override {
    theta_hat = z.head(numParameters());
  }
  const Vector& actuatorTorque() const override;
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;
  // M_hat indefinite, the sampled margin exceeded, J M_hat^-1 J^T singular
  // (paper_controller_failure.hpp), at the last evaluated q and theta_hat.
  Status explainFailure(double Ts, std::string& why) const override;

  const PaperControllerParams& params() const { return law_.params(); }
  // The fixed-size path (paper_law.hpp's PaperLawFixedData) runs the paper's parts (Taylor source,
  // gradient law, no projection) when n, r, l and r p fit it; on by default. false: the
  // dynamic-size parts (the baseline). Configuration time.
  void setFixedSize(bool on);
  bool fixedSize() const { return fixed_on_; }
  // The dynamic-size parts' route when no part reads Y (the parameter law's readsRegressor() false,
  // no projection) and the model forms the products without Y (productsWithoutRegressor()): Y
  // theta_hat and Y^T xb2 by RobotModel::regressorProducts, Y not formed; on by default where
  // allowed. false: the regressor route (the baseline). Configuration time.
  void setRegressorFree(bool on);
  bool regressorFree() const;
  // Identifiability of theta on the constrained motion so far (composite law's record; rank 0
  // otherwise). Allocates; not for the loop.
  Identifiability identifiability() const { return adaptation_->identifiability(); }

 private:
  // A block of z: offset and size.
  struct Block {
    int offset = 0, size = 0;
  };

  Status evaluateParts(double t, const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                       const VectorCRef& z, VectorRef tau, VectorRef zdot) noexcept;
  struct FixedPath;
  template <class Work, int Rp>
  struct FixedPathOf;
  static constexpr int kMaxRp = 7;  // r p of the bounded fixed-size path

  PaperLaw law_;
  PaperLawData data_;
  std::unique_ptr<ParameterAdaptation> adaptation_;
  std::unique_ptr<MultiplierSource> source_;
  std::vector<std::unique_ptr<ParameterProjector>> projectors_;
  Block adapt_blk_, source_blk_, eps_blk_;
  int nz_ = 0;
  int n_src_signals_ = 0, n_adapt_signals_ = 0;
  std::vector<int> n_proj_signals_;
  std::unique_ptr<FixedPath> fixed_;  // null when the sizes or the parts do not fit
  bool fixed_on_ = false;
  bool have_q0_ = false;
  Vector q0_, qd0_;
  Status pending_ = Status::Ok;
  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  Vector last_q_, last_theta_;  // the last evaluated state, for explainFailure() (dynamic parts)
  double last_eps_ = 0.0;       // trouble to report on the next evaluate (a bad force reading)
};

// The parts PaperController composes, from its parameters (configuration time; may throw).
std::unique_ptr<MultiplierSource> makeMultiplierSource(const RobotModel& model,
                                                       const HolonomicConstraint& constraint,
                                                       const PaperControllerParams& params);
std::unique_ptr<ParameterAdaptation> makeParameterAdaptation(const RobotModel& model,
                                                             const HolonomicConstraint& constraint,
                                                             const PaperControllerParams& params);
std::vector<std::unique_ptr<ParameterProjector>> makeParameterProjectors(
    const RobotModel& model, const PaperControllerParams& params);

}  // namespace apfc

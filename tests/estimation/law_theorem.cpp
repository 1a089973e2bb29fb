// Theorem 1 of the paper on its own scenario, where its hypotheses hold: the multiplier known
// exactly (an oracle source: the plant's own multiplier, the true model at the current torque, so
// e_lambda = 0 and the Taylor coefficients drop out of E), no disturbance (eta = 0), K_v = 30 I
// and P = 3 I above 1/2 (eq. 46), and rho_f large enough that the force error stays in the set
// the proof assumes, |f - f_d| <= rho_f / |I + K_f| (eq. 42; f = J^T lambda). Then eq. 49-51 give
//   V = 1/2 (xb1^T xb1 + xb2^T M xb2 + theta_tilde^T Gamma1 theta_tilde + k_eps eps^2)   (eq. 47)
// non-increasing (the eps weight of N in eq. 40 is the one whose rate is -eps^2, as in eq. 48;
// k_eps = 1 here, so it is the paper's K_eps^-1 either way).
// The tolerance on each increase of V is the integration error: RK4 at dt = 1e-4 s on a smooth
// solution, ~(dt)^4 |d^5 V / dt^5| per step, bounded here by 1e-9 V(0) per output interval.
#include <gtest/gtest.h>

#include <iostream>

#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/estimation/multiplier_source.hpp"
#include "paper_scenario.hpp"

using namespace apfc;
using namespace apfc::test;

namespace {

// lambda_hat = the plant's multiplier: the model multiplier with the TRUE parameters at the
// current torque (affine, the law solves the loop), no state.
class OracleSource final : public MultiplierSource {
 public:
  OracleSource(const RobotModel& model, const HolonomicConstraint& constraint)
      : theta_(model.parameters()),
        mm_(model, constraint),
        a_(Vector::Zero(constraint.dim())),
        L_(Matrix::Zero(constraint.dim(), model.nq())),
        lambda_(Vector::Zero(constraint.dim())) {}
  int stateSize() const override { return 0; }
  void initialState(double, const JointStart&, VectorRef) override {}
  Status estimate(double, const VectorCRef& q, const VectorCRef& qd, const VectorCRef&,
                  const VectorCRef&, VectorRef a, MatrixRef B) noexcept override {
    const Status st = mm_.affine(theta_, q, qd, a_, L_);
    a = a_;
    B = L_;
    return st;
  }
  bool dependsOnTorque() const override { return true; }
  Status derivative(const LawPoint& p, const VectorCRef&, VectorRef) noexcept override {
    lambda_ = a_ + L_ * p.tau;
    return Status::Ok;
  }
  const Vector& value() const override { return lambda_; }

 private:
  Vector theta_;
  ModelMultiplierEstimator mm_;
  Vector a_;
  Matrix L_;
  Vector lambda_;
};

}  // namespace

TEST(LawTheorem, LyapunovFunctionDoesNotIncreaseAndForceErrorStaysBounded) {
  ScenarioOptions so;
  so.duration = 6.0;  // past the start-up transient, before eps makes du stiff for RK4
  PaperScenario sc(so);
  PaperControllerParams p = PaperScenario::paperParams();
  p.rho_f = 20.0;  // eq. 44 in effect: the bound of eq. 42 must hold for the measured f - f_d
  // E(0) in Omega_1 (hypothesis 1): the arm starts on the reference, q(0) = q_d(0) = 0 and
  // qd(0) = qd_d(0) = [1, -2] (on the table: the manifold is q2 = -2 q1), so that the force error
  // starts small; theta_tilde(0) = [0.5, 0.5] and eps(0) = 100 as in the paper
  auto refgen = sc.makeReference();
  Vector q = Vector::Zero(2), qd(2);
  qd << 1.0, -2.0;
  refgen->complete(q, qd);
  PaperController ctrl(sc.model(), sc.table(), p,
                       std::make_unique<OracleSource>(sc.model(), sc.table()));
  Reference ref(2, 1, 2);
  ref.lambda_d << so.lambda_d;
  SimulationOptions opt;
  opt.duration = so.duration;
  opt.integrator.dt = so.dt;
  const SimulationResult res = simulateContinuous(sc.dynamics(), ctrl, *refgen, ref, q, qd, opt);
  ASSERT_TRUE(res.ok()) << res.message;

  const TrajectoryLog& log = res.log;
  const Vector theta = sc.model().parameters();
  auto rd = sc.model().createData();
  auto cd = sc.table().createData();
  Matrix M(2, 2), J(1, 2);
  const double f_bound = p.rho_f / 2.0;  // eq. 42: |I + K_f| = 2 (spectral norm, K_f = I)
  double V0 = 0.0, V_prev = 0.0, worst_rise = 0.0, worst_force = 0.0;
  for (long k = 0; k < log.numRows(); ++k) {
    Vector qk(2), dqk(2), qdk(2), dqdk(2), th(2);
    for (int i = 0; i < 2; ++i) {
      const std::string s = std::to_string(i + 1);
      qk[i] = log.at(k, log.column("q_" + s));
      dqk[i] = log.at(k, log.column("dq_" + s));
      qdk[i] = log.at(k, log.column("qd_" + s));
      dqdk[i] = log.at(k, log.column("dqd_" + s));
      th[i] = log.at(k, log.column("theta_hat_" + s));
    }
    const double eps = log.at(k, log.column("eps"));
    const Vector x1 = qk - qdk;
    const Vector x2 = dqk - dqdk + p.P * x1;
    const Vector tt = theta - th;
    sc.model().mass(theta, qk, *rd, M);
    const double V =
        0.5 * (x1.squaredNorm() + x2.dot(M * x2) + tt.dot(p.Gamma1 * tt) + p.k_eps * eps * eps);
    if (k == 0) V0 = V;
    if (k > 0) worst_rise = std::max(worst_rise, V - V_prev);
    V_prev = V;
    // f - f_d = J^T (lambda - lambda_d)
    sc.table().jacobian(qk, *cd, J);
    const double dl = log.at(k, log.column("lambda_1")) - log.at(k, log.column("lambda_d_1"));
    worst_force = std::max(worst_force, (J.transpose() * dl).norm());
  }
  std::cout << "V(0) = " << V0 << ", V(end) = " << V_prev << ", largest rise of V between rows "
            << worst_rise << "; max |f - f_d| = " << worst_force << " N m (eq. 42 bound " << f_bound
            << ")\n";
  EXPECT_LE(worst_force, f_bound);   // eq. 42
  EXPECT_LE(worst_rise, 1e-9 * V0);  // eq. 47 non-increasing
  EXPECT_LT(V_prev, V0);             // and it did decrease
}

// The paper's section V scenario for the estimation tests and the observability report: the
// two-link arm on the worktable, q1d = sin t, q1(0) = 0.1, the gains of eq. 64, and a few
// variants (link 2 length, table height, sampled mode). Builds, runs and summarises one run.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "apfc/constraint/worktable.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/model/two_link.hpp"
#include "apfc/sim/analytic_plant.hpp"
#include "apfc/sim/simulation.hpp"
#include "apfc/trajectory/constrained_reference.hpp"

namespace apfc::test {

struct ScenarioOptions {
  double l2 = 1.0;         // link 2 length [m] (paper: 1)
  double lc2 = 0.5;        // link 2 centre of mass [m] (paper: 0.5); I2 = m2 l2^2 / 12
  double y0 = 0.0;         // table height [m] (paper: 0)
  double amplitude = 1.0;  // q1d = amplitude sin t [rad] (paper: 1); the tip stays on the table
                           // only while |l1 sin q1 - y0| <= l2
  double q1_0 = 0.1;       // q1(0) [rad] (paper: 0.1); qd(0) = 0
  double lambda_d = 6.0;   // desired multiplier [N] (eq. 62)
  double duration = 20.0;  // [s]
  bool sampled = false;    // false: continuous (the paper); true: sampled controller
  double control_period = 1e-3;  // sampled mode [s]
  double dt = 1e-4;              // RK4 step [s]
};

// Scalars of one run, over the second half (t >= t_half) unless said otherwise.
struct RunSummary {
  bool ok = false;
  std::string message;
  double t_half = 10.0;
  double max_force_error = 0.0;      // max |lambda - lambda_d|, t >= t_half [N]
  double max_estimate_error = 0.0;   // max |lambda - lambda_hat|, t >= t_half [N]
  double max_pos_error = 0.0;        // max |q - q_d|_inf, t >= t_half [rad]
  double rms_pos_error = 0.0;        // rms |q - q_d|_2, t >= t_half [rad]
  double max_pos_error_all = 0.0;    // max |q - q_d|_inf over the whole run [rad]
  double max_Jxb2 = 0.0;             // max |J xb2|, t >= t_half [rad/s]
  double rms_Jxb2 = 0.0;             // rms |J xb2|, t >= t_half [rad/s]
  double max_lambda_hat = 0.0;       // max |lambda_hat|, t >= t_half [N]
  double mean_force_error = 0.0;     // mean (lambda - lambda_d), t >= t_half [N]
  Vector theta_hat_end;              // theta_hat at the end
  double theta_rel_error_end = 0.0;  // max_i |theta_hat_i / theta_i - 1| at the end
};

class PaperScenario {
 public:
  explicit PaperScenario(const ScenarioOptions& o = ScenarioOptions()) : opt_(o) {
    TwoLinkParams tp;
    tp.l2 = o.l2;
    tp.lc2 = o.lc2;
    tp.I2 = tp.m2 * o.l2 * o.l2 / 12.0;
    model_ = std::make_unique<TwoLinkModel>(tp, TwoLinkParameterization::Masses);
    table_ = std::make_unique<PlanarWorktable>(std::vector<double>{tp.l1, o.l2}, o.y0);
    q0_ = Vector(2);
    qd0_ = Vector::Zero(2);
    q0_ << o.q1_0, -2.0 * o.q1_0;
    makeReference()->complete(q0_, qd0_);
    dyn_ = std::make_unique<ConstrainedDynamics>(*model_, model_->parameters(), *table_, nullptr,
                                                 DynamicsOptions{});
  }

  // The gains of eq. 64 and section V: K_v = 30 I, P = 3 I, K_f = 1, Gamma1 = Gamma3 = 10 I,
  // rho_f = 1, k_eps = 1, eps0 = 100, theta_hat0 = [0.5, 0.5], Taylor p = 2, T = 0.4.
  static PaperControllerParams paperParams() {
    PaperControllerParams cp;
    cp.K_v = 30.0 * Matrix::Identity(2, 2);
    cp.P = 3.0 * Matrix::Identity(2, 2);
    cp.K_f = Matrix::Identity(2, 2);
    cp.Gamma1 = 10.0 * Matrix::Identity(2, 2);
    cp.Gamma3 = 10.0 * Matrix::Identity(2, 2);
    cp.B = Matrix::Identity(2, 2);
    cp.theta_hat0 = Vector::Constant(2, 0.5);
    return cp;
  }

  const TwoLinkModel& model() const { return *model_; }
  const PlanarWorktable& table() const { return *table_; }
  ConstrainedDynamics& dynamics() { return *dyn_; }
  const Vector& q0() const { return q0_; }
  const Vector& qd0() const { return qd0_; }
  const ScenarioOptions& options() const { return opt_; }

  // q1d = sin t on the elbow branch (eq. 61), a fresh generator per run.
  std::unique_ptr<ConstrainedReference> makeReference() const {
    Vector qg(2);
    qg << 0.0, -0.2;  // elbow branch seed
    return std::make_unique<ConstrainedReference>(*table_, std::vector<int>{0},
                                                  JointTrajectory({SineLaw{opt_.amplitude}}), qg);
  }

  // Runs the controller (built here from cp) and keeps it for inspection.
  SimulationResult run(const PaperControllerParams& cp) {
    refgen_ = makeReference();
    Vector q = q0_, qd = qd0_;
    refgen_->complete(q, qd);  // seeds the generator's Newton solve at the start, like a driver
    ctrl_ = std::make_unique<PaperController>(*model_, *table_, cp);
    ctrl_->setInitialJointState(q0_, qd0_);
    Reference ref(2, 1, 2);
    ref.lambda_d << opt_.lambda_d;
    SimulationOptions so;
    so.duration = opt_.duration;
    so.integrator.dt = opt_.dt;
    if (!opt_.sampled) return simulateContinuous(*dyn_, *ctrl_, *refgen_, ref, q0_, qd0_, so);
    so.mode = SimulationOptions::Mode::Sampled;
    so.control_period = opt_.control_period;
    AnalyticPlant plant(*dyn_, so.integrator);
    return simulateSampled(plant, *ctrl_, *refgen_, ref, q0_, qd0_, so);
  }

  PaperController& controller() { return *ctrl_; }

  // Second-half summary of a run's log.
  RunSummary summarize(const SimulationResult& res, double t_half = 10.0) const {
    RunSummary s;
    s.ok = res.ok();
    s.message = res.message;
    s.t_half = t_half;
    const TrajectoryLog& L = res.log;
    const int ct = L.column("t"), cl = L.column("lambda_1"), ch = L.column("lambda_hat_1"),
              cd = L.column("lambda_d_1"), cj = L.column("J_xb2_1");
    const int cq[2] = {L.column("q_1"), L.column("q_2")};
    const int cr[2] = {L.column("qd_1"), L.column("qd_2")};
    const int cth[2] = {L.column("theta_hat_1"), L.column("theta_hat_2")};
    long count = 0;
    double sum_e2 = 0.0, sum_j2 = 0.0, sum_f = 0.0;
    for (long i = 0; i < L.numRows(); ++i) {
      const double e1 = L.at(i, cq[0]) - L.at(i, cr[0]), e2 = L.at(i, cq[1]) - L.at(i, cr[1]);
      const double einf = std::max(std::abs(e1), std::abs(e2));
      s.max_pos_error_all = std::max(s.max_pos_error_all, einf);
      if (L.at(i, ct) < t_half - 1e-12) continue;
      ++count;
      const double lam = L.at(i, cl);
      s.max_force_error = std::max(s.max_force_error, std::abs(lam - L.at(i, cd)));
      s.max_estimate_error = std::max(s.max_estimate_error, std::abs(lam - L.at(i, ch)));
      s.max_lambda_hat = std::max(s.max_lambda_hat, std::abs(L.at(i, ch)));
      s.max_pos_error = std::max(s.max_pos_error, einf);
      s.max_Jxb2 = std::max(s.max_Jxb2, std::abs(L.at(i, cj)));
      sum_e2 += e1 * e1 + e2 * e2;
      sum_j2 += L.at(i, cj) * L.at(i, cj);
      sum_f += lam - L.at(i, cd);
    }
    if (count > 0) {
      s.rms_pos_error = std::sqrt(sum_e2 / count);
      s.rms_Jxb2 = std::sqrt(sum_j2 / count);
      s.mean_force_error = sum_f / count;
    }
    if (L.numRows() > 0) {
      const long last = L.numRows() - 1;
      s.theta_hat_end = Vector(2);
      for (int k = 0; k < 2; ++k) {
        s.theta_hat_end[k] = L.at(last, cth[k]);
        s.theta_rel_error_end = std::max(
            s.theta_rel_error_end, std::abs(s.theta_hat_end[k] / model_->parameters()[k] - 1.0));
      }
    }
    return s;
  }

 private:
  ScenarioOptions opt_;
  std::unique_ptr<TwoLinkModel> model_;
  std::unique_ptr<PlanarWorktable> table_;
  std::unique_ptr<ConstrainedReference> refgen_;
  std::unique_ptr<ConstrainedDynamics> dyn_;
  std::unique_ptr<PaperController> ctrl_;
  Vector q0_, qd0_;
};

}  // namespace apfc::test

// Gains designed from the model (control/tuning.hpp): on random arms and their tasks the designed
// gains satisfy the sampled loop's margins, and explicit gains that violate them are detected
// with the margin's number; the cutoff's schedule takes its time from the reference's period.
#include "apfc/control/tuning.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/constraint/task_sphere.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/random_chain.hpp"
#include "apfc/scenario/scenario.hpp"
#include "tune_command.hpp"

namespace apfc {
namespace {

struct ArmTask {
  explicit ArmTask(std::uint64_t seed) : arm(rbd::randomArm(seed)) {}
  rbd::RandomArm arm;
  std::shared_ptr<const rbd::Chain> chain;
  std::unique_ptr<rbd::ChainRobotModel> model;
  std::unique_ptr<HolonomicConstraint> constraint;
  TuningProblem problem;
};

// The arm's task: base parameters 20 % low, the lap's postures with velocities and accelerations
// by central differences over the period (periodic).
std::unique_ptr<ArmTask> makeTask(std::uint64_t seed, double Ts) {
  auto t = std::make_unique<ArmTask>(seed);
  t->chain = std::make_shared<const rbd::Chain>(t->arm.chain);
  rbd::ChainRobotModelOptions opt;
  opt.parameterisation = rbd::Parameterisation::Base;
  t->model = std::make_unique<rbd::ChainRobotModel>(t->chain, Eigen::Vector3d(0, 0, -9.81), opt);
  if (t->arm.sphere) {
    t->constraint = std::make_unique<TaskSphereConstraint>(t->chain, t->arm.sphere_centre,
                                                           t->arm.sphere_radius);
  } else {
    t->constraint = std::make_unique<TaskPlaneConstraint>(t->chain, Eigen::Vector3d(0, 0, -1),
                                                          t->arm.plane_offset);
  }
  TuningProblem& p = t->problem;
  p.model = t->model.get();
  p.constraint = t->constraint.get();
  p.theta_hat0 = 0.8 * t->model->parameters();
  p.q0 = t->arm.q0;
  p.Ts = Ts;
  const auto& lap = t->arm.lap;
  const int N = static_cast<int>(lap.size());
  const double dt = t->arm.period / N;
  for (int k = 0; k < N; ++k) {
    const Vector& qm = lap[static_cast<std::size_t>((k + N - 1) % N)];
    const Vector& qp = lap[static_cast<std::size_t>((k + 1) % N)];
    const Vector& q = lap[static_cast<std::size_t>(k)];
    p.path.push_back({q, (qp - qm) / (2.0 * dt), (qp - 2.0 * q + qm) / (dt * dt)});
  }
  return t;
}

TEST(Tuning, DesignedGainsKeepTheSampledLoopStableOnRandomArms) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto t = makeTask(seed, 1e-3);
    const TuningResult g = designGains(t->problem);
    const int n = t->model->nq();
    if (seed <= 3) {
      std::printf(
          "arm %d (n = %d, %s): omega_v %.3g rad/s, K_v [%.3g .. %.3g], P %.3g, eps_min "
          "%.3g, Gamma1 [%.3g .. %.3g], k_e %.3g, lambda_f %.3g; bound %.3f (joint %d), "
          "max joint radius %.4f, (46) %.3g, composite %.3g\n",
          static_cast<int>(seed), n, t->arm.sphere ? "bowl" : "plane", g.omega_v,
          g.K_v.diagonal().minCoeff(), g.K_v.diagonal().maxCoeff(), g.P(0), g.eps_min,
          g.Gamma1.minCoeff(), g.Gamma1.maxCoeff(), g.composite_gain, g.filter_bandwidth,
          g.margins.bound, g.margins.joint + 1, g.margins.joint_radius.maxCoeff(),
          g.margins.condition46, g.margins.composite_bound);
    }
    EXPECT_TRUE(g.margins.stable()) << seed << ": " << g.margins.violation();
    // the design's budget (half the limit) is met, not just the limit
    EXPECT_LE(g.margins.bound, 1.0 + 1e-9) << seed;
    EXPECT_GT(g.margins.bound, 0.5) << seed;  // and it is used: the design is not timid
    EXPECT_LT(g.margins.joint_radius.maxCoeff(), 1.0) << seed;
    EXPECT_GT(g.margins.condition46, 0.0);
    EXPECT_NEAR(g.margins.composite_bound, 1e-3 * g.omega_a, 1e-9 * g.omega_a);
    EXPECT_TRUE(g.K_v.allFinite() && g.Gamma1.allFinite() && (g.Gamma1.array() > 0).all());
    EXPECT_TRUE(g.margins.violation().empty());
    // the checker agrees with the design's own margins
    const TuningMargins c = checkGains(t->problem, g.K_v, Matrix(g.P.asDiagonal()), g.eps_min,
                                       Matrix(g.Gamma1.asDiagonal()), g.composite_gain);
    EXPECT_NEAR(c.bound, g.margins.bound, 1e-12);
  }
}

// Random arm 15: a wrist whose small inertia turns along the path makes lambda_max(M_hat^-1
// M_hat(q0)) large, so K_v = omega_v M_hat(q0) would be held to a low bandwidth (0.84 rad/s in the
// suite's scenario); the path's harmonic mean as K_v's shape keeps the budget at a higher one.
TEST(Tuning, HarmonicMeanShapeLiftsTheBandwidthOfATurningWrist) {
  const auto t = makeTask(15, 1e-3);
  const TuningProblem& p = t->problem;
  const int n = t->model->nq();
  auto rd = t->model->createData();
  Matrix M0(n, n), M(n, n);
  t->model->mass(p.theta_hat0, p.q0, *rd, M0);
  double c_path = 0.0;
  for (const PathSample& s : p.path) {
    t->model->mass(p.theta_hat0, s.q, *rd, M);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> es(M0, M, Eigen::EigenvaluesOnly);
    c_path = std::max(c_path, es.eigenvalues().maxCoeff());
  }
  const double omega_m0 = 0.5 / ((1.0 + p.param_error) * p.Ts * c_path);
  const TuningResult g = designGains(p);
  std::printf("arm 15: omega_v %.3g rad/s with K_v = omega_v M_hat(q0), %.3g designed\n", omega_m0,
              g.omega_v);
  EXPECT_LT(omega_m0, 10.0);
  EXPECT_GT(g.omega_v, 5.0 * omega_m0);
  EXPECT_TRUE(g.margins.stable()) << g.margins.violation();
  EXPECT_LE(g.margins.bound, 1.0 + 1e-9);
}

TEST(Tuning, CutoffScheduleTakesAQuarterOfTheReferencesPeriod) {
  // two laps: the reference first returns to its start after one period, and the schedule's time
  // constant is a quarter of it; the default design keeps the cutoff constant (T = 0)
  auto t = makeTask(4, 1e-3);
  TuningProblem& p = t->problem;
  const std::size_t N = p.path.size();
  p.path_dt = t->arm.period / static_cast<double>(N);
  for (std::size_t k = 0; k < N; ++k) p.path.push_back(p.path[k]);
  TuningOptions o;
  EXPECT_EQ(designGains(p, o).composite_cutoff_time, 0.0);
  o.cutoff_final = 1e-4;
  const TuningResult g = designGains(p, o);
  EXPECT_NEAR(g.composite_cutoff_time, 0.25 * t->arm.period, 1e-9);
  EXPECT_EQ(g.composite_cutoff, 1e-4);
  EXPECT_EQ(g.composite_cutoff_start, 1e-3);
}

TEST(Tuning, ExplicitGainsThatViolateTheMarginAreDetected) {
  const auto t = makeTask(2, 1e-3);
  const int n = t->model->nq(), l = t->model->numParameters();
  const TuningResult g = designGains(t->problem);
  // the robust term's damping at eps_min = 0.01 (rho^2 / eps^2 = 1e4) on the lightest joint
  const TuningMargins m = checkGains(t->problem, g.K_v, Matrix(g.P.asDiagonal()), 0.01,
                                     Matrix(g.Gamma1.asDiagonal()), g.composite_gain);
  EXPECT_FALSE(m.stable());
  EXPECT_GT(m.bound, 2.0);
  EXPECT_NE(m.violation().find("sampled loop"), std::string::npos);
  std::ostringstream number;
  number << m.bound;
  EXPECT_NE(m.violation().find(number.str()), std::string::npos) << m.violation();
  std::printf("eps_min 0.01: %s\n", m.violation().c_str());
  // and the per-joint model agrees that some joint's loop is unstable
  EXPECT_GT(m.joint_radius.maxCoeff(), 1.0);
  // a composite gain 10x beyond the design's bound of 2
  const TuningMargins c = checkGains(t->problem, g.K_v, Matrix(g.P.asDiagonal()), g.eps_min,
                                     Matrix(g.Gamma1.asDiagonal()),
                                     g.composite_gain * 2.0 / g.margins.composite_bound * 10.0);
  EXPECT_NEAR(c.composite_bound, 20.0, 1e-9);
  EXPECT_NE(c.violation().find("composite"), std::string::npos);
  // (46) violated by a tiny P
  const TuningMargins p46 = checkGains(t->problem, g.K_v, 1e-6 * Matrix::Identity(n, n), g.eps_min,
                                       Matrix::Identity(l, l), 0.0);
  EXPECT_LT(p46.condition46, 0.0);
  EXPECT_NE(p46.violation().find("(46)"), std::string::npos);
}

TEST(Tuning, IiwaTableScenario) {
  // the shipped sensorless iiwa task, its hand gains against the designed ones
  const auto s =
      loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless_hand.yaml");
  const TuningProblem p = cli::tuningProblem(*s);
  const TuningResult g = designGains(p);
  std::printf("iiwa14 designed:\n%s", cli::tuningYaml(g).c_str());
  EXPECT_TRUE(g.margins.stable()) << g.margins.violation();
  const TuningMargins hand = checkGains(p, s->paper.K_v, s->paper.P, s->paper.eps_min,
                                        s->paper.Gamma1, s->paper.composite.gain);
  std::printf(
      "iiwa14 hand gains: bound %.3f (joint %d), joint radii up to %.4f, (46) %.3g, "
      "composite %.3g %s\n",
      hand.bound, hand.joint + 1, hand.joint_radius.maxCoeff(), hand.condition46,
      hand.composite_bound, hand.violation().c_str());
  // the hand gains run at 1 kHz: the check must not call them unstable in the sampled loop
  EXPECT_LT(hand.bound, 2.0);
}

}  // namespace
}  // namespace apfc

// Properties of the composed paper controller over every multiplier source x parameter law x model
// (two-link of the paper, planar 3R and iiwa14 from their URDFs), through one factory:
//  - closed loop in sampled mode: every torque and state finite, and no allocation in any update
//    after the first (counting operator new and EIGEN_RUNTIME_NO_MALLOC, this binary links the
//    guarded copy of the core), the measured source included;
//  - identical results on rerun (bit for bit);
//  - a force reading of the wrong size is reported on the next evaluate, with tau zero.
// Theorem 1 (Lyapunov function of eq. 47, force bound of eq. 42): law_theorem.cpp.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/sim/analytic_plant.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#include "paper_scenario.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "the property suite must be built with EIGEN_RUNTIME_NO_MALLOC"
#endif

#include "counting_new.hpp"

using namespace apfc;
using namespace apfc::test;

namespace {

// A robot, its constraint through q0, the gains of its scenario file, the number of samples run.
struct ModelCase {
  std::string name;
  std::unique_ptr<RobotModel> model;
  std::unique_ptr<HolonomicConstraint> constraint;
  Vector q0;
  PaperControllerParams params;
  int samples = 0;
};

// planar3 and iiwa14 with the base parameters, the plane through the tool point at q0
ModelCase chainCase(const std::string& name, const Eigen::Vector3d& gravity,
                    const Eigen::Vector3d& normal, const Vector& q0) {
  const std::string dir = std::string(APFC_SOURCE_DIR) + "/models/";
  rbd::Pose tool;
  tool.p = Eigen::Vector3d(0.0, 0.0, name == "iiwa14" ? 0.05 : 0.0);
  auto chain = std::make_shared<const rbd::Chain>(
      urdf::loadChainFromUrdf(dir + name + ".urdf", "", "", tool));
  rbd::ChainRobotModelOptions mo;
  mo.parameterisation = rbd::Parameterisation::Base;
  ModelCase c;
  c.name = name;
  c.model = std::make_unique<rbd::ChainRobotModel>(chain, gravity, mo);
  TaskPlaneConstraint through0(chain, normal, 0.0);
  auto cd = through0.createData();
  Vector phi(1);
  through0.phi(q0, *cd, phi);
  c.constraint = std::make_unique<TaskPlaneConstraint>(chain, normal, phi[0]);
  c.q0 = q0;
  return c;
}

// The gains of the scenario files, theta_hat0 = 0.8 theta: scenarios/planar3_table.yaml (Gamma1 =
// 10 I) and iiwa14_table_sensorless.yaml (scaled: Gamma1_i = 2 / max(|theta_hat0_i|, 1e-3)^2 capped
// at 2e6, eps_min = 1, the inertia floor at 2e-4 kg m^2).
PaperControllerParams chainParams(const RobotModel& m, const Vector& K_v, bool iiwa) {
  const int n = m.nq(), l = m.numParameters();
  PaperControllerParams p;
  p.K_v = K_v.asDiagonal();
  p.P = 3.0 * Matrix::Identity(n, n);
  p.K_f = Matrix::Identity(n, n);
  p.theta_hat0 = 0.8 * m.parameters();
  Vector g(l);
  for (int i = 0; i < l; ++i)
    g[i] =
        iiwa ? std::min(2e6, 2.0 / std::pow(std::max(std::abs(p.theta_hat0[i]), 1e-3), 2)) : 10.0;
  p.Gamma1 = g.asDiagonal();
  p.Gamma3 = 10.0 * Matrix::Identity(2, 2);
  p.B = Matrix::Identity(n, n);
  if (iiwa) {
    p.eps_min = 1.0;
    p.composite.gain = 10.0;
    p.inertia_floor = 2.0e-4;
  }
  return p;
}

std::vector<ModelCase> models() {
  std::vector<ModelCase> out;
  {
    PaperScenario sc;
    ModelCase c;
    c.name = "two_link";
    c.model = std::make_unique<TwoLinkModel>(sc.model());
    c.constraint = std::make_unique<PlanarWorktable>(std::vector<double>{1.0, 1.0}, 0.0);
    c.q0 = sc.q0();
    c.params = PaperScenario::paperParams();
    c.samples = 2000;
    out.push_back(std::move(c));
  }
  {
    Vector q0(3);
    q0 << 0.3, 0.6, 0.6;
    ModelCase c = chainCase("planar3", Eigen::Vector3d(0, 0, -9.81), Eigen::Vector3d(0, 1, 0), q0);
    c.params = chainParams(*c.model, Vector::Constant(3, 30.0), false);
    c.samples = 1000;
    out.push_back(std::move(c));
  }
  {
    Vector q0(7);
    q0 << 0.0, 0.7, 0.0, -1.3, 0.0, 1.1, 0.0;
    Vector kv(7);
    kv << 40, 40, 20, 20, 4, 3, 0.2;
    ModelCase c = chainCase("iiwa14", Eigen::Vector3d(0, 0, -9.81), Eigen::Vector3d(0, 0, -1), q0);
    c.params = chainParams(*c.model, kv, true);
    c.samples = 300;
    out.push_back(std::move(c));
  }
  return out;
}

// Every source the registry offers (estimator x model_multiplier.torque x filter, blend of each
// observable) and both parameter laws.
struct Choice {
  std::string name;
  std::function<void(PaperControllerParams&)> apply;
};

std::vector<Choice> sources() {
  using E = MultiplierEstimator;
  return {
      {"taylor", [](PaperControllerParams& p) { p.estimator = E::Taylor; }},
      {"model_multiplier", [](PaperControllerParams& p) { p.estimator = E::ModelMultiplier; }},
      {"model_multiplier held",
       [](PaperControllerParams& p) {
         p.estimator = E::ModelMultiplier;
         p.model_multiplier.torque = MultiplierTorque::Held;
         p.model_multiplier.time_constant = 0.005;
       }},
      {"model_multiplier filtered",
       [](PaperControllerParams& p) {
         p.estimator = E::ModelMultiplier;
         p.model_multiplier.time_constant = 0.01;
       }},
      {"momentum_observer", [](PaperControllerParams& p) { p.estimator = E::MomentumObserver; }},
      {"measured", [](PaperControllerParams& p) { p.estimator = E::Measured; }},
      {"blend model_multiplier", [](PaperControllerParams& p) { p.estimator = E::Blend; }},
      {"blend momentum_observer",
       [](PaperControllerParams& p) {
         p.estimator = E::Blend;
         p.blend.source = E::MomentumObserver;
       }},
  };
}

std::vector<Choice> laws() {
  return {{"gradient", [](PaperControllerParams& p) { p.adaptation = AdaptationLaw::Gradient; }},
          {"composite", [](PaperControllerParams& p) { p.adaptation = AdaptationLaw::Composite; }}};
}

struct LoopRun {
  Status status = Status::Ok;
  long allocations = 0, eigen_allocations = 0;
  bool finite = true;
  std::vector<double> trace;  // tau and z of every sample
};

// Sampled closed loop on the true model holding q0 at lambda_d = 5 N from a 0.02 rad offset.
LoopRun run(const ModelCase& mc, const PaperControllerParams& params) {
  const int n = mc.model->nq(), r = mc.constraint->dim();
  ConstrainedDynamics dyn(*mc.model, mc.model->parameters(), *mc.constraint, nullptr,
                          DynamicsOptions{});
  AnalyticPlant plant(dyn, IntegratorOptions{});
  PaperController ctrl(*mc.model, *mc.constraint, params);
  Vector q = mc.q0, qd = Vector::Zero(n);
  q[0] += 0.02;
  ctrl.setInitialJointState(q, qd);
  SampledController sampled(ctrl, 1e-3);
  sampled.reset(0.0);
  LoopRun out;
  if ((out.status = plant.reset(0.0, q, qd)) != Status::Ok) return out;
  Reference ref(n, r, mc.constraint->sensorDim());
  ref.q = mc.q0;
  ref.qd.setZero();
  ref.qdd.setZero();
  ref.lambda_d.setConstant(5.0);
  Vector tau = Vector::Zero(n), lambda(r);
  for (int k = 0; k < mc.samples; ++k) {
    if (ctrl.usesForceMeasurement()) {
      if ((out.status = plant.multipliers(tau, lambda)) != Status::Ok) return out;
    }
    // the controller's sample under both guards (not the first: it is the warm-up)
    const long news0 = g_news.load(), eigen0 = g_eigen_failures.load();
    if (k > 0) {
      Eigen::internal::set_is_malloc_allowed(false);
      g_counting.store(true);
    }
    if (ctrl.usesForceMeasurement()) ctrl.setForceMeasurement(lambda);
    out.status = sampled.update(1e-3 * k, plant.q(), plant.qd(), ref, tau);
    g_counting.store(false);
    Eigen::internal::set_is_malloc_allowed(true);
    out.allocations += g_news.load() - news0;
    out.eigen_allocations += g_eigen_failures.load() - eigen0;
    if (out.status != Status::Ok) return out;
    out.finite = out.finite && tau.allFinite() && sampled.state().allFinite();
    out.trace.insert(out.trace.end(), tau.data(), tau.data() + n);
    out.trace.insert(out.trace.end(), sampled.state().data(),
                     sampled.state().data() + sampled.state().size());
    if ((out.status = plant.advance(1e-3, tau)) != Status::Ok) return out;
  }
  return out;
}

}  // namespace

TEST(LawProperties, EveryCombinationIsFiniteAllocationFreeAndRepeatable) {
  int combinations = 0;
  for (const ModelCase& mc : models()) {
    for (const Choice& src : sources()) {
      for (const Choice& law : laws()) {
        PaperControllerParams p = mc.params;
        src.apply(p);
        law.apply(p);
        const std::string tag = mc.name + ", " + src.name + ", " + law.name;
        const LoopRun a = run(mc, p);
        ASSERT_EQ(a.status, Status::Ok) << tag << ": " << toString(a.status);
        EXPECT_TRUE(a.finite) << tag;
        EXPECT_EQ(a.allocations, 0) << tag << ": operator new in the loop";
        EXPECT_EQ(a.eigen_allocations, 0) << tag << ": " << g_first_eigen_failure;
        const LoopRun b = run(mc, p);
        EXPECT_TRUE(a.trace == b.trace) << tag << ": a rerun differs";
        ++combinations;
      }
    }
  }
  EXPECT_EQ(combinations, 3 * 8 * 2);
}

TEST(LawProperties, WrongSizedForceReadingIsReported) {
  PaperScenario sc;
  PaperControllerParams p = PaperScenario::paperParams();
  p.estimator = MultiplierEstimator::Measured;
  PaperController ctrl(sc.model(), sc.table(), p);
  Vector z(ctrl.stateSize()), zdot(ctrl.stateSize()), tau(2);
  ctrl.initialState(0.0, z);
  Reference ref(2, 1, 2);
  ref.q = sc.q0();
  ref.qd.setZero();
  ref.qdd.setZero();
  ref.lambda_d << 6.0;
  const Vector qd = Vector::Zero(2);
  ctrl.setForceMeasurement(Vector::Constant(2, 1.0));  // r = 1 expected
  tau.setConstant(7.0);
  EXPECT_EQ(ctrl.evaluate(0.0, sc.q0(), qd, ref, z, tau, zdot), Status::SizeMismatch);
  EXPECT_TRUE(tau.isZero(0.0)) << "tau on failure: " << tau.transpose();
  // reported once: the next evaluate with a good reading succeeds
  ctrl.setForceMeasurement(Vector::Constant(1, 6.0));
  EXPECT_EQ(ctrl.evaluate(0.0, sc.q0(), qd, ref, z, tau, zdot), Status::Ok);
  EXPECT_DOUBLE_EQ(ctrl.lambdaHat()[0], 6.0);
}

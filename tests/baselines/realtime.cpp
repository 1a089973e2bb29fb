// Real-time safety of the baselines: after one warm-up call, 1000 sampled updates of
// ReducedStateController, ImpedanceController and PaperController with the measured multiplier
// (adaptive_sensor), each fed a force reading, and 1000 ForceSensor readings with filter and
// noise, allocate nothing. Two guards: a counting global operator new and EIGEN_RUNTIME_NO_MALLOC
// (Eigen's own malloc, reported through the recording eigen_assert of eigen_guard.hpp); this binary
// links the core copy built with both (tests/estimation/CMakeLists.txt).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>
#include <random>
#include <string>

#include "apfc/control/impedance_controller.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/control/reduced_state_controller.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/sim/force_sensor.hpp"
#include "paper_scenario.hpp"
#include "toy_chain.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "the real-time test must be built with EIGEN_RUNTIME_NO_MALLOC"
#endif

#include "counting_new.hpp"

namespace {

using namespace apfc;
using namespace apfc::test;

constexpr int kUpdates = 1000;

// Counts operator new calls and Eigen heap use inside f.
struct Counts {
  long news = 0, eigen = 0;
};
Counts allocationsOf(const std::function<void()>& f) {
  const long n0 = g_news.load(), e0 = g_eigen_failures.load();
  Eigen::internal::set_is_malloc_allowed(false);
  g_counting.store(true);
  f();
  g_counting.store(false);
  Eigen::internal::set_is_malloc_allowed(true);
  return {g_news.load() - n0, g_eigen_failures.load() - e0};
}

struct Arm {
  std::unique_ptr<RobotModel> model;
  std::unique_ptr<HolonomicConstraint> constraint;
  std::vector<Vector> q, qd;  // states on the constraint
};

// The paper's two-link arm on the worktable (r = 1) and the toy 4-joint chain (r = 2).
std::vector<Arm> arms() {
  std::vector<Arm> out;
  std::mt19937 rng(5);
  for (int which = 0; which < 2; ++which) {
    Arm a;
    Vector qc;
    if (which == 0) {
      a.model = std::make_unique<TwoLinkModel>(TwoLinkParams{}, TwoLinkParameterization::Masses);
      a.constraint = std::make_unique<PlanarWorktable>(std::vector<double>{1.0, 1.0}, 0.1);
      qc = Vector(2);
      qc << 0.3, -0.5;
    } else {
      a.model = std::make_unique<ToyChainModel>();
      qc = Vector(4);
      qc << 0.4, -0.3, 0.2, 0.5;
      a.constraint = std::make_unique<ToyChainConstraint>(qc);
    }
    for (int k = 0; k < kUpdates + 1; ++k) {
      Vector q, qd;
      randomConstrainedState(*a.constraint, qc, 0.2, 1.0, rng, q, qd);
      a.q.push_back(q);
      a.qd.push_back(qd);
    }
    out.push_back(std::move(a));
  }
  return out;
}

// kUpdates sampled updates, each after a force reading (the true multiplier through the sensor),
// with lambda_d given or (worktable) F_sd; the warm-up call is outside the guard.
void expectSampledLoopAllocatesNothing(Controller& ctrl, Arm& a, bool cartesian,
                                       const std::string& tag) {
  const int n = a.model->nq(), r = a.constraint->dim(), m = a.constraint->sensorDim();
  ConstrainedDynamics dyn(*a.model, a.model->parameters(), *a.constraint, nullptr, {});
  ForceSensorParams fp;
  fp.noise_std = 0.1;
  ForceSensor sensor(r, fp);
  SampledController sampled(ctrl, 1e-3);
  Reference ref(n, r, m);
  ref.lambda_d.setConstant(6.0);
  if (cartesian) {
    ref.cartesian_force = true;
    ref.F_sd.setZero();
    ref.F_sd[m - 1] = 6.0;
  }
  Vector tau = Vector::Zero(n), qdd(n), lambda(r);
  sampled.reset(0.0);
  ASSERT_EQ(dyn.solve(0.0, a.q[0], a.qd[0], tau, qdd, lambda), Status::Ok) << tag;
  sensor.reset(lambda);
  ctrl.setForceMeasurement(sensor.last());
  ref.q = a.q[0];
  ASSERT_EQ(sampled.update(0.0, a.q[0], a.qd[0], ref, tau), Status::Ok) << tag;
  Status worst = Status::Ok;
  const Counts c = allocationsOf([&] {
    for (int k = 1; k <= kUpdates; ++k) {
      Status s = dyn.solve(1e-3 * k, a.q[k], a.qd[k], tau, qdd, lambda);
      ctrl.setForceMeasurement(sensor.measure(1e-3, lambda));
      ref.q = a.q[k - 1];
      ref.qd = a.qd[k - 1];
      if (s == Status::Ok) s = sampled.update(1e-3 * k, a.q[k], a.qd[k], ref, tau);
      if (s != Status::Ok) worst = s;
    }
  });
  EXPECT_EQ(worst, Status::Ok) << tag;
  EXPECT_EQ(c.news, 0) << tag << ": operator new called";
  EXPECT_EQ(c.eigen, 0) << tag << ": " << g_first_eigen_failure;
}

}  // namespace

TEST(BaselinesRealTime, GuardsDetectAllocations) {
  const Counts c = allocationsOf([] {
    std::vector<int> v(10);
    (void)v;
    Eigen::VectorXd x(3);
    (void)x;
  });
  EXPECT_GE(c.news, 1);
  EXPECT_GE(c.eigen, 1);
}

TEST(BaselinesRealTime, ReducedStateUpdateDoesNotAllocate) {
  for (auto& a : arms()) {
    const int n = a.model->nq(), r = a.constraint->dim();
    ReducedStateParams p;
    p.K_p = 100.0 * Matrix::Identity(n, n);
    p.K_d = 20.0 * Matrix::Identity(n, n);
    p.K_F = 0.5 * Matrix::Identity(r, r);
    p.theta = a.model->parameters();
    ReducedStateController ctrl(*a.model, *a.constraint, p);
    const std::string tag = "reduced_state, n = " + std::to_string(n);
    expectSampledLoopAllocatesNothing(ctrl, a, false, tag);
    if (a.constraint->sensorDim() > 0)
      expectSampledLoopAllocatesNothing(ctrl, a, true, tag + ", F_sd");
  }
}

TEST(BaselinesRealTime, ImpedanceUpdateDoesNotAllocate) {
  for (auto& a : arms()) {
    const int n = a.model->nq();
    ImpedanceParams p;
    p.K = 400.0 * Matrix::Identity(n, n);
    p.D = 40.0 * Matrix::Identity(n, n);
    p.theta_hat0 = 0.5 * a.model->parameters();
    ImpedanceController ctrl(*a.model, *a.constraint, p);
    const std::string tag = "impedance, n = " + std::to_string(n);
    expectSampledLoopAllocatesNothing(ctrl, a, false, tag);
    if (a.constraint->sensorDim() > 0)
      expectSampledLoopAllocatesNothing(ctrl, a, true, tag + ", F_sd");
  }
}

TEST(BaselinesRealTime, AdaptiveSensorUpdateDoesNotAllocate) {
  for (auto& a : arms()) {
    const int n = a.model->nq(), r = a.constraint->dim(), l = a.model->numParameters();
    PaperControllerParams p;
    p.K_v = 30.0 * Matrix::Identity(n, n);
    p.P = 3.0 * Matrix::Identity(n, n);
    p.K_f = Matrix::Identity(n, n);
    p.Gamma1 = 10.0 * Matrix::Identity(l, l);
    p.Gamma3 = 10.0 * Matrix::Identity(r * p.taylor.p, r * p.taylor.p);
    p.B = Matrix::Identity(n, n);
    p.theta_hat0 = 0.5 * a.model->parameters();
    p.estimator = MultiplierEstimator::Measured;
    PaperController ctrl(*a.model, *a.constraint, p);
    ASSERT_TRUE(ctrl.usesForceMeasurement());
    const std::string tag = "adaptive_sensor, n = " + std::to_string(n);
    expectSampledLoopAllocatesNothing(ctrl, a, false, tag);
  }
}

TEST(BaselinesRealTime, ForceSensorReadingDoesNotAllocate) {
  ForceSensorParams p;
  p.bandwidth = 50.0;
  p.noise_std = 0.2;
  p.bias = 0.1;
  ForceSensor s(2, p);
  const Vector lam = Vector::Constant(2, 6.0);
  s.reset(lam);
  s.measure(1e-3, lam);
  double sum = 0.0;
  const Counts c = allocationsOf([&] {
    for (int k = 0; k < kUpdates; ++k) sum += s.measure(1e-3, lam)[0];
  });
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.eigen, 0) << g_first_eigen_failure;
}

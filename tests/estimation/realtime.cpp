// Real-time safety of every estimator update and of PaperController in each new configuration:
// after one warm-up call, 1000 updates allocate nothing. Two guards: a counting global operator
// new (any C++ allocation) and EIGEN_RUNTIME_NO_MALLOC with set_is_malloc_allowed(false) (Eigen's
// own malloc), the latter reported through the recording eigen_assert of eigen_guard.hpp. This
// binary links a copy of the core built with both (tests/estimation/CMakeLists.txt).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <string>

#include "apfc/control/adaptation.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/estimation/momentum_observer.hpp"
#include "paper_scenario.hpp"
#include "toy_chain.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "the real-time test must be built with EIGEN_RUNTIME_NO_MALLOC"
#endif

#include "counting_new.hpp"

namespace {

using namespace apfc;
using namespace apfc::test;

// Guards a scope: counts operator new calls and forbids Eigen heap use.
class NoAllocScope {
 public:
  NoAllocScope() : news0_(g_news.load()), eigen0_(g_eigen_failures.load()) {
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting.store(true);
  }
  ~NoAllocScope() { release(); }
  void release() {
    g_counting.store(false);
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long news() const { return g_news.load() - news0_; }
  long eigenFailures() const { return g_eigen_failures.load() - eigen0_; }

 private:
  long news0_, eigen0_;
};

#define EXPECT_NO_ALLOCATION(scope, what)                                           \
  do {                                                                              \
    (scope).release();                                                              \
    EXPECT_EQ((scope).news(), 0) << what << ": operator new called";                \
    EXPECT_EQ((scope).eigenFailures(), 0) << what << ": " << g_first_eigen_failure; \
  } while (false)

constexpr int kUpdates = 1000;

struct Setup {
  std::unique_ptr<RobotModel> model;
  std::unique_ptr<HolonomicConstraint> constraint;
  std::vector<Vector> q, qd, tau;  // kUpdates states on the constraint and torques
};

std::vector<Setup> setups() {
  std::vector<Setup> out;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int which = 0; which < 2; ++which) {
    Setup s;
    Vector qc;
    if (which == 0) {
      s.model = std::make_unique<TwoLinkModel>(TwoLinkParams{}, TwoLinkParameterization::Masses);
      s.constraint = std::make_unique<PlanarWorktable>(std::vector<double>{1.0, 1.0}, 0.1);
      qc = Vector(2);
      qc << 0.3, -0.5;
    } else {
      s.model = std::make_unique<ToyChainModel>();
      qc = Vector(4);
      qc << 0.4, -0.3, 0.2, 0.5;
      s.constraint = std::make_unique<ToyChainConstraint>(qc);
    }
    for (int k = 0; k < kUpdates + 1; ++k) {
      Vector q, qd;
      randomConstrainedState(*s.constraint, qc, 0.2, 1.0, rng, q, qd);
      Vector tau(q.size());
      for (int i = 0; i < tau.size(); ++i) tau[i] = 5.0 * U(rng);
      s.q.push_back(q);
      s.qd.push_back(qd);
      s.tau.push_back(tau);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

TEST(RealTime, GuardsDetectAllocations) {
  // the guards themselves: a std::vector growth and an Eigen dynamic temporary are caught
  {
    NoAllocScope g;
    std::vector<int> v(10);
    (void)v;
    g.release();
    EXPECT_GE(g.news(), 1);
  }
  {
    Vector a = Vector::Ones(50);
    NoAllocScope g;
    const double s = (a + a).eval().sum();  // a temporary VectorXd
    g.release();
    EXPECT_GE(g.eigenFailures(), 1) << s;
  }
}

TEST(RealTime, EstimatorUpdatesDoNotAllocate) {
  for (auto& s : setups()) {
    const int n = s.model->nq(), r = s.constraint->dim(), l = s.model->numParameters();
    const std::string tag = "n = " + std::to_string(n);
    const Vector theta = s.model->parameters();
    const Vector theta_dot = Vector::Constant(l, 0.01);
    auto cd = s.constraint->createData();
    Matrix J(r, n);
    s.constraint->jacobian(s.q[0], *cd, J);
    const Matrix F = J.transpose();

    ModelMultiplierEstimator mm(*s.model, *s.constraint);
    MomentumObserver obs(*s.model, *s.constraint, MomentumObserverParams{});
    TangentPredictionFilter tpf(*s.model, *s.constraint, 10.0);
    Vector lam(r), sobs(n), robs(n), sdot(n), x(tpf.stateSize()), xdot(tpf.stateSize()), tf(n);
    Matrix Yf(n, l);
    obs.initialState(theta, s.q[0], s.qd[0], sobs);
    ASSERT_EQ(tpf.initialState(s.q[0], s.qd[0], x), Status::Ok);
    // warm-up
    ASSERT_EQ(mm.estimate(theta, s.q[0], s.qd[0], s.tau[0], lam), Status::Ok);
    ASSERT_EQ(mm.estimateFixedPoint(theta, s.q[0], s.qd[0], s.tau[0], F, lam), Status::Ok);
    mm.torqueMap();
    ASSERT_EQ(obs.residual(theta, s.q[0], s.qd[0], sobs, robs, lam), Status::Ok);
    obs.stateDerivative(theta, theta_dot, s.q[0], s.qd[0], s.tau[0], robs, sdot);
    ASSERT_EQ(tpf.evaluate(s.q[0], s.qd[0], s.tau[0], x, Yf, tf, xdot), Status::Ok);
    {
      NoAllocScope g;
      for (int k = 1; k <= kUpdates; ++k) mm.estimate(theta, s.q[k], s.qd[k], s.tau[k], lam);
      EXPECT_NO_ALLOCATION(g, "ModelMultiplierEstimator::estimate, " + tag);
    }
    {
      NoAllocScope g;
      for (int k = 1; k <= kUpdates; ++k) {
        mm.estimateFixedPoint(theta, s.q[k], s.qd[k], s.tau[k], F, lam);
        mm.torqueMap();
      }
      EXPECT_NO_ALLOCATION(g, "ModelMultiplierEstimator::estimateFixedPoint, " + tag);
    }
    {
      NoAllocScope g;
      for (int k = 1; k <= kUpdates; ++k) {
        obs.residual(theta, s.q[k], s.qd[k], sobs, robs, lam);
        obs.stateDerivative(theta, theta_dot, s.q[k], s.qd[k], s.tau[k], robs, sdot);
        sobs += 1e-3 * sdot;
      }
      EXPECT_NO_ALLOCATION(g, "MomentumObserver, " + tag);
    }
    {
      NoAllocScope g;
      for (int k = 1; k <= kUpdates; ++k) {
        tpf.evaluate(s.q[k], s.qd[k], s.tau[k], x, Yf, tf, xdot);
        x += 1e-3 * xdot;
      }
      EXPECT_NO_ALLOCATION(g, "TangentPredictionFilter::evaluate, " + tag);
    }
  }
}

namespace {

PaperControllerParams paramsFor(int n, int r, int l) {
  PaperControllerParams cp;
  cp.K_v = 30.0 * Matrix::Identity(n, n);
  cp.P = 3.0 * Matrix::Identity(n, n);
  cp.K_f = Matrix::Identity(n, n);
  cp.Gamma1 = 10.0 * Matrix::Identity(l, l);
  cp.Gamma3 = 10.0 * Matrix::Identity(r * 2, r * 2);
  cp.B = Matrix::Identity(n, n);
  cp.theta_hat0 = Vector::Constant(l, 0.5);
  cp.eps_min = 0.1;
  return cp;
}

struct Config {
  const char* name;
  void (*apply)(PaperControllerParams&);
};

const Config kConfigs[] = {
    {"taylor (paper)", [](PaperControllerParams&) {}},
    {"model_multiplier current",
     [](PaperControllerParams& p) { p.estimator = MultiplierEstimator::ModelMultiplier; }},
    {"model_multiplier current, filtered",
     [](PaperControllerParams& p) {
       p.estimator = MultiplierEstimator::ModelMultiplier;
       p.model_multiplier.time_constant = 0.01;
     }},
    {"model_multiplier held, filtered",
     [](PaperControllerParams& p) {
       p.estimator = MultiplierEstimator::ModelMultiplier;
       p.model_multiplier.torque = MultiplierTorque::Held;
       p.model_multiplier.time_constant = 0.01;
     }},
    {"momentum_observer",
     [](PaperControllerParams& p) { p.estimator = MultiplierEstimator::MomentumObserver; }},
    {"blend model_multiplier",
     [](PaperControllerParams& p) { p.estimator = MultiplierEstimator::Blend; }},
    {"blend momentum_observer",
     [](PaperControllerParams& p) {
       p.estimator = MultiplierEstimator::Blend;
       p.blend.source = MultiplierEstimator::MomentumObserver;
     }},
    {"model_multiplier + composite, bounded",
     [](PaperControllerParams& p) {
       p.estimator = MultiplierEstimator::ModelMultiplier;
       p.adaptation = AdaptationLaw::Composite;
       p.theta_min = Vector::Constant(p.theta_hat0.size(), 0.1);
       p.theta_max = Vector::Constant(p.theta_hat0.size(), 2.0);
     }},
    {"momentum_observer + composite",
     [](PaperControllerParams& p) {
       p.estimator = MultiplierEstimator::MomentumObserver;
       p.adaptation = AdaptationLaw::Composite;
     }},
    {"model_multiplier + composite, inertia floor always active",
     [](PaperControllerParams& p) {
       p.estimator = MultiplierEstimator::ModelMultiplier;
       p.adaptation = AdaptationLaw::Composite;
       p.inertia_floor = 1e3;  // above every eigenvalue: the projection runs at every update
     }},
};

}  // namespace

TEST(RealTime, PaperControllerDoesNotAllocate) {
  // SampledController::update = applyEvent (when due) + evaluate + advance + normalize; and the
  // logging path signals()
  for (auto& s : setups()) {
    const int n = s.model->nq(), r = s.constraint->dim(), l = s.model->numParameters();
    for (const Config& cfg : kConfigs) {
      const std::string tag = std::string(cfg.name) + ", n = " + std::to_string(n);
      PaperControllerParams cp = paramsFor(n, r, l);
      cfg.apply(cp);
      PaperController ctrl(*s.model, *s.constraint, cp);
      ctrl.setInitialJointState(s.q[0], s.qd[0]);
      SampledController sampled(ctrl, 1e-3);
      sampled.reset(0.0);
      Reference ref(n, r, s.constraint->sensorDim());
      ref.lambda_d.setConstant(6.0);
      Vector tau(n), sig(static_cast<int>(ctrl.signalNames().size()));
      ref.q = s.q[0];
      ASSERT_EQ(sampled.update(0.0, s.q[0], s.qd[0], ref, tau), Status::Ok) << tag;
      ctrl.signals(sig);
      NoAllocScope g;
      for (int k = 1; k <= kUpdates; ++k) {
        ref.q = s.q[k - 1];
        ref.qd = s.qd[k - 1];
        sampled.update(1e-3 * k, s.q[k], s.qd[k], ref, tau);
        ctrl.signals(sig);
      }
      EXPECT_NO_ALLOCATION(g, tag);
    }
  }
}

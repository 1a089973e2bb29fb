// Benchmarks of the core on the paper scenario: one sampled controller update, whole 20 s runs in
// both modes, and the Taylor estimator's cost early and late in a run.
#include <benchmark/benchmark.h>

#include "apfc/constraint/jacobian_rate.hpp"
#include "apfc/control/adaptation.hpp"
#include "apfc/control/paper_controller.hpp"
#include "apfc/control/projected_regressors.hpp"
#include "apfc/control/pseudo_inertia_step.hpp"
#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/estimation/taylor_estimator.hpp"
#include "apfc/model/rbd/pseudo_inertia.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/sim/analytic_plant.hpp"
#include "apfc/trajectory/constrained_reference.hpp"
#include "pseudo_inertia_step_previous.hpp"

using namespace apfc;

namespace {

std::unique_ptr<Scenario> paper(const std::vector<std::string>& sets = {}) {
  return loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link.yaml", sets);
}

// One SampledController::update on the two-link (state and reference fixed): the paper's law
// (Arg 0, scenarios/paper_2link.yaml) and the sensorless law (Arg 1, paper_2link_sensorless.yaml:
// model multiplier + composite adaptation), with the paper controller's fixed-size path (second
// Arg 1; the sensorless parts have none) or its dynamic-size parts (0, the baseline).
void BM_SampledUpdate_TwoLink(benchmark::State& st) {
  auto sc = st.range(0) == 0
                ? paper()
                : loadScenario(
                      std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link_sensorless.yaml", {});
  auto c = sc->makeController();
  auto* pc = dynamic_cast<PaperController*>(c.get());
  if (pc) pc->setFixedSize(st.range(1) == 1);
  auto refgen = sc->makeReference();
  SampledController s(*c, 1e-3);
  Reference ref = sc->ref_template;
  refgen->evaluate(0.5, ref);
  Eigen::VectorXd q = sc->q0, qd = sc->qd0, tau(2);
  qd << 0.3, -0.6;
  if (st.range(0) == 1) {
    // at a state of the reference: off it, the composite law at a frozen state drives theta_hat
    // until M_hat is indefinite
    q = ref.q;
    qd = ref.qd;
  }
  double t = 0.0;
  long k = 0;
  for (auto _ : st) {
    if (s.update(t, q, qd, ref, tau) != Status::Ok) {
      st.SkipWithError("the update failed");
      break;
    }
    benchmark::DoNotOptimize(tau.data());
    t += 1e-6;  // stay inside one Taylor interval
    // the state back to its start every 1024 samples (about 1 s of the run): left to decay for
    // millions of samples, eps (eq. 35) sticks at a subnormal number, whose arithmetic costs more
    // than the whole law (no run gets there: 20 s take eps0 = 100 down to 2e-7)
    if ((++k & 1023) == 0) s.reset(t);
  }
  st.SetLabel(pc && pc->fixedSize() ? "fixed-size path" : "dynamic-size (baseline)");
}
BENCHMARK(BM_SampledUpdate_TwoLink)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->ArgNames({"sensorless", "fixed"});

#ifdef APFC_HAVE_URDF
// One SampledController::update on the iiwa14 (scenarios/iiwa14_table.yaml: 7 joints, 43 base
// parameters, a plane constraint), the paper's law (Arg 0) and the sensorless law of
// scenarios/iiwa14_table_sensorless.yaml (model multiplier, natural composite adaptation on the
// full parameters, designed gains, composite term normalised per direction; Arg 1) and the
// composite law of scenarios/iiwa14_table_sensorless.yaml with the plain composite term (Arg 3),
// of scenarios/iiwa14_table_sensorless_hand.yaml (43 base parameters, hand gains, inertia floor;
// Arg 2), at a state of the reference: the average over samples, the metric's refresh every tenth
// included (BM_CompositeMetric below times it alone).
void BM_SampledUpdate_Iiwa14(benchmark::State& st) {
  static const char* const kFile[4] = {
      "/scenarios/iiwa14_table.yaml", "/scenarios/iiwa14_table_sensorless.yaml",
      "/scenarios/iiwa14_table_sensorless_hand.yaml", "/scenarios/iiwa14_table_sensorless.yaml"};
  std::vector<std::string> sets;
  if (st.range(0) == 3) sets.push_back("controller.composite.metric=plain");
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + kFile[st.range(0)], sets);
  auto c = sc->makeController();
  auto refgen = sc->makeReference();
  SampledController s(*c, 1e-3);
  Reference ref = sc->ref_template;
  refgen->evaluate(0.5, ref);
  Eigen::VectorXd q = ref.q, qd = ref.qd, tau(7);
  // one sample per period, so the composite record and the metric's refresh come every tenth
  // sample as in a run; the state at rest at one q is restarted each 1000 samples (1 s), outside
  // the timing (held that long, the least-squares term drives theta_hat to overflow in ~27 s)
  const double dt = 1e-3;
  double t = 0.0;
  long k = 0;
  s.reset(0.0);
  for (auto _ : st) {
    if (++k == 1000) {
      st.PauseTiming();
      k = 0;
      t = 0.0;
      s.reset(0.0);
      st.ResumeTiming();
    }
    if (s.update(t, q, qd, ref, tau) != Status::Ok) {
      st.SkipWithError("the update failed");
      break;
    }
    benchmark::DoNotOptimize(tau.data());
    t += dt;
  }
  static const char* const kLabel[4] = {"paper law", "sensorless, natural composite, least squares",
                                        "sensorless, composite (hand file)",
                                        "sensorless, natural composite, plain"};
  st.SetLabel(kLabel[st.range(0)]);
}
BENCHMARK(BM_SampledUpdate_Iiwa14)->DenseRange(0, 3)->ArgName("sensorless");

// The composite filter's Jdot (7 x 1 on the iiwa's table) at a state of the reference: the task
// constraint's direct form from the kinematics of q (Arg 0) and the polarization of 14 Jdot qd
// calls it replaced (Arg 1, the baseline).
void BM_JacobianRate_Iiwa14(benchmark::State& st) {
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless.yaml");
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  refgen->evaluate(0.5, ref);
  const HolonomicConstraint& c = *sc->constraint;
  auto data = c.createData();
  const int n = c.nq(), r = c.dim();
  Eigen::MatrixXd Jd(r, n);
  Eigen::VectorXd v(n), hp(r), hm(r);
  const bool polar = st.range(0) == 1;
  for (auto _ : st) {
    if (polar) {
      jacobianRateByPolarization(c, ref.q, ref.qd, *data, Jd, v, hp, hm);
    } else {
      jacobianRate(c, ref.q, ref.qd, *data, Jd, v, hp, hm);
    }
    benchmark::DoNotOptimize(Jd.data());
  }
  st.SetLabel(polar ? "polarization, 2n Jdot qd (baseline)" : "direct");
}
BENCHMARK(BM_JacobianRate_Iiwa14)->Arg(0)->Arg(1)->ArgName("polarization");

// The model multiplier's affine estimate lambda_hat = a + L tau on the iiwa's table (r = 1, the
// designed file's full parameters at 0.8 of the true ones) at a state of the reference: the
// closed form of one constraint (Arg 0) and the route through M_hat^-1 J^T and S_hat's Cholesky
// factor (Arg 1, the baseline).
void BM_ModelMultiplierAffine_Iiwa14(benchmark::State& st) {
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless.yaml");
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  refgen->evaluate(0.5, ref);
  ModelMultiplierEstimator mm(*sc->model, *sc->constraint);
  const Eigen::VectorXd theta = 0.8 * sc->model->parameters();
  Eigen::VectorXd a(1);
  Eigen::MatrixXd L(1, sc->model->nq());
  const bool general = st.range(0) == 1;
  for (auto _ : st) {
    const Status s = general ? mm.affineGeneral(theta, ref.q, ref.qd, a, L)
                             : mm.affine(theta, ref.q, ref.qd, a, L);
    if (s != Status::Ok) {
      st.SkipWithError("the estimate failed");
      break;
    }
    benchmark::DoNotOptimize(L.data());
  }
  st.SetLabel(general ? "M^-1 J^T and S's factor (baseline)" : "r = 1 closed form");
}
BENCHMARK(BM_ModelMultiplierAffine_Iiwa14)->Arg(0)->Arg(1)->ArgName("general");

// The composite filter's evaluate on the iiwa's table (n 7, r 1, l 70) after a sampled step at a
// state of the reference: the columns in one pass (Arg 0) and through projectedRegressors() and
// whole-matrix updates (Arg 1, the baseline).
void BM_TangentFilter_Iiwa14(benchmark::State& st) {
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_sensorless.yaml");
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  refgen->evaluate(0.5, ref);
  TangentPredictionFilter f(*sc->model, *sc->constraint, 20.0);
  f.setFusedColumns(st.range(0) == 0);
  const int n = f.nq(), l = f.numParameters();
  Eigen::VectorXd x(f.stateSize()), xdot(f.stateSize()), tau = Eigen::VectorXd::Ones(n), tf(n);
  Eigen::MatrixXd Yf(n, l);
  f.initialState(ref.q, ref.qd, x);
  x[x.size() - 1] = 1e-3;
  for (auto _ : st) {
    if (f.evaluate(ref.q, ref.qd, tau, x, Yf, tf, xdot) != Status::Ok) {
      st.SkipWithError("the filter failed");
      break;
    }
    benchmark::DoNotOptimize(xdot.data());
  }
  st.SetLabel(st.range(0) ? "projectedRegressors (baseline)" : "one pass");
}
BENCHMARK(BM_TangentFilter_Iiwa14)->Arg(0)->Arg(1)->ArgName("previous");
#endif

// The composite filter's projected regressors N Phi and N Xi - Ndot Phi at the iiwa's sizes
// (n = 7, r = 1, l = 70, the full parameters): through J, O(r n l) (Arg 0), and the dense n x n
// products they replaced (Arg 1, the baseline). Timing only: the inputs are random.
void BM_ProjectedRegressors(benchmark::State& st) {
  const int n = 7, r = 1, l = 70;
  const Eigen::MatrixXd J = Eigen::MatrixXd::Random(r, n), Jd = Eigen::MatrixXd::Random(r, n),
                        Jp = Eigen::MatrixXd::Random(n, r), Jpd = Eigen::MatrixXd::Random(n, r),
                        N = Eigen::MatrixXd::Random(n, n), Nd = Eigen::MatrixXd::Random(n, n),
                        Phi = Eigen::MatrixXd::Random(n, l), Xi = Eigen::MatrixXd::Random(n, l);
  Eigen::MatrixXd NPhi(n, l), out(n, l);
  const bool dense = st.range(0) == 1;
  for (auto _ : st) {
    if (dense) {
      projectedRegressorsDense(N, Nd, Phi, Xi, NPhi, out);
    } else {
      projectedRegressors(J, Jd, Jp, Jpd, N, Nd, Phi, Xi, NPhi, out);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(NPhi.data());
  }
  st.SetLabel(dense ? "dense n x n products (baseline)" : "through J");
}
BENCHMARK(BM_ProjectedRegressors)->Arg(0)->Arg(1)->ArgName("dense");

// The natural law's sampled step of one link's pseudo-inertia (pseudo_inertia_step.hpp): the
// Paterson-Stockmeyer exponential with the conditioning bound from L^-1 (Arg 0), the eigen-solve
// route (Arg 1, the first baseline) and the Horner exponential with kappa_1 through the inverse
// (Arg 2, the previous route, bench/pseudo_inertia_step_previous.hpp), on an iiwa-sized link (4 kg,
// 0.1 m from the joint) and a rate of its size (second Arg 1: |A|_1 = 0.012, degree 6) or 30 times
// that (30: |A|_1 = 0.35, degree 11 and one squaring, as in BM_SampledUpdate_Iiwa14's drift; a run
// of iiwa14_table_sensorless.yaml sampled stays below |A|_1 = 0.0075, degree 2 to 3).
void BM_PseudoInertiaStep(benchmark::State& st) {
  // J = [Sigma, m c; m c^T, m], Sigma = m c c^T + diag(2, 3, 0.5) 1e-3
  const double m = 4.0;
  const Eigen::Vector3d c(0.0, 0.03, 0.1);
  Eigen::Matrix4d J;
  J.topLeftCorner<3, 3>() =
      m * c * c.transpose() + Eigen::Vector3d(2e-3, 3e-3, 5e-4).asDiagonal().toDenseMatrix();
  J.topRightCorner<3, 1>() = m * c;
  J.bottomLeftCorner<1, 3>() = m * c.transpose();
  J(3, 3) = m;
  rbd::Vector10 rate;
  rate << 0.3, 0.01, -0.02, 0.05, 0.004, 0.001, -0.002, 0.003, 0.001, 0.002;
  rate *= static_cast<double>(st.range(1));
  Eigen::Matrix4d Jd = rbd::pseudoInertia(rate), Jp;
  const int route = static_cast<int>(st.range(0));
  for (auto _ : st) {
    benchmark::DoNotOptimize(Jd.data());
    const bool ok = route == 1   ? pseudoInertiaStepByEigen(J, Jd, 1e-3, Jp)
                    : route == 2 ? bench::pseudoInertiaStepPrevious(J, Jd, 1e-3, Jp)
                                 : pseudoInertiaStep(J, Jd, 1e-3, Jp);
    if (!ok) {
      st.SkipWithError("the link is not consistent");
      break;
    }
    benchmark::DoNotOptimize(Jp.data());
  }
  static const char* const kLabel[3] = {"Paterson-Stockmeyer, bound from L^-1",
                                        "eigen-solves (baseline)",
                                        "Horner, kappa_1 by the inverse (previous)"};
  st.SetLabel(kLabel[route]);
}
BENCHMARK(BM_PseudoInertiaStep)->ArgsProduct({{0, 1, 2}, {1, 30}})->ArgNames({"route", "rate"});

// The reference generator (Newton completion of q2, velocity and acceleration), per sample.
void BM_ConstrainedReference_TwoLink(benchmark::State& st) {
  auto sc = paper();
  auto refgen = sc->makeReference();
  Reference ref = sc->ref_template;
  double t = 0.0;
  for (auto _ : st) {
    refgen->evaluate(t, ref);
    benchmark::DoNotOptimize(ref.qdd.data());
    t += 1e-3;
  }
}
BENCHMARK(BM_ConstrainedReference_TwoLink);

// The plant's KKT solve (one right-hand-side evaluation) on the same state: r = 1 in closed form
// (Arg 0) and the general path through S's Cholesky factor (Arg 1, the baseline), each with the
// fixed-maximum-size workspace (second Arg 1) and the dynamic-size one (0, the baseline). The time
// moves by 1e-12 s per call, so that the kept last solve is never reused.
void BM_ConstrainedDynamicsSolve_TwoLink(benchmark::State& st) {
  auto sc = paper();
  DynamicsOptions o;
  o.fixed_size = st.range(1) == 1;
  ConstrainedDynamics dyn(*sc->model, sc->model->parameters(), *sc->constraint, nullptr, o);
  Eigen::VectorXd q = sc->q0, qd(2), tau(2), qdd(2), lambda(1);
  qd << 0.3, -0.6;
  tau << 1.0, -2.0;
  const bool general = st.range(0) == 1;
  double t = 0.0;
  for (auto _ : st) {
    if (general) {
      dyn.solveGeneral(t, q, qd, tau, qdd, lambda);
    } else {
      dyn.solve(t, q, qd, tau, qdd, lambda);
    }
    benchmark::DoNotOptimize(qdd.data());
    t += 1e-12;
  }
  st.SetLabel(std::string(general ? "general (baseline)" : "r = 1 closed form") +
              (dyn.fixedSize() ? ", fixed-size" : ", dynamic-size (baseline)"));
}
BENCHMARK(BM_ConstrainedDynamicsSolve_TwoLink)
    ->ArgsProduct({{0, 1}, {1, 0}})
    ->ArgNames({"general", "fixed"});

// The whole 20 s paper run, sampled at 1 kHz, the plant by RK4 at `dt` (1 ms: one step a sample),
// with the plant's fixed-size workspace (second Arg 1) or the dynamic-size one (0, the baseline).
void BM_PaperRun_Sampled1kHz(benchmark::State& st) {
  const double dt = st.range(0) == 0 ? 1e-3 : 1e-4;
  auto sc = paper({"simulation.mode=sampled", "simulation.dt=" + std::to_string(dt)});
  sc->dynamics.fixed_size = st.range(1) == 1;
  for (auto _ : st) {
    RunOutput out = runScenario(*sc);
    if (!out.result.ok()) st.SkipWithError(out.result.message.c_str());
    benchmark::DoNotOptimize(out.result.log.numRows());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(20.0, benchmark::Counter::kIsIterationInvariantRate);
  st.SetLabel(std::string(st.range(0) == 0 ? "plant dt 1 ms" : "plant dt 0.1 ms") +
              (st.range(1) == 1 ? ", fixed-size plant" : ", dynamic-size plant (baseline)"));
}
BENCHMARK(BM_PaperRun_Sampled1kHz)
    ->ArgsProduct({{0, 1}, {1, 0}})
    ->ArgNames({"dt", "fixed"})
    ->Unit(benchmark::kMillisecond);

// The whole 20 s paper run in continuous mode (RK4, dt = 0.1 ms: the scenario default), with the
// fixed-size plant workspace (Arg 1) or the dynamic-size one (0, the baseline); Arg 2: the
// reproducible regime controller.eps_min = 0.1 over [0, 8] s (the integrator comparison's).
void BM_PaperRun_Continuous(benchmark::State& st) {
  const bool reproducible = st.range(0) == 2;
  auto sc = reproducible ? paper({"controller.eps_min=0.1", "simulation.duration=8"}) : paper();
  sc->dynamics.fixed_size = st.range(0) >= 1;
  for (auto _ : st) {
    RunOutput out = runScenario(*sc);
    if (!out.result.ok()) st.SkipWithError(out.result.message.c_str());
    benchmark::DoNotOptimize(out.result.log.numRows());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(reproducible ? 8.0 : 20.0, benchmark::Counter::kIsIterationInvariantRate);
  st.SetLabel(reproducible       ? "eps_min 0.1, 8 s"
              : st.range(0) == 1 ? "fixed-size plant"
                                 : "dynamic-size plant (baseline)");
}
BENCHMARK(BM_PaperRun_Continuous)->Arg(1)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond);

// The paper's reference (q2 from eq. 61 by Newton) at 1 kHz: the scalar Newton solve (Arg 0) or
// the general solver (Arg 1, the baseline); the same bits (test ConstrainedReference.*).
void BM_PaperReference_1kHz(benchmark::State& st) {
  auto sc = paper();
  auto* ref = dynamic_cast<ConstrainedReference*>(sc->makeReference().release());
  if (ref == nullptr) return st.SkipWithError("not a ConstrainedReference");
  std::unique_ptr<ConstrainedReference> owned(ref);
  ref->setGenericSolve(st.range(0) == 1);
  Reference r = sc->ref_template;
  double t = 0.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(ref->evaluate(t, r));
    t += 1e-3;
  }
  st.SetLabel(st.range(0) == 1 ? "general solver (baseline)" : "scalar Newton");
}
BENCHMARK(BM_PaperReference_1kHz)->Arg(0)->Arg(1);

// The Taylor estimator's per-update work (eq. 10 and 33) at t = 1 s and t = 1000 s: O(p r), the
// same at any time because only the active interval's coefficients exist.
void BM_TaylorUpdate(benchmark::State& st) {
  const double t_run = static_cast<double>(st.range(0));
  TaylorParams tp;  // p = 2, T = 0.4
  TaylorSeriesEstimator est(1, tp);
  Eigen::VectorXd psi(2), lam(1), s(1), w(2);
  est.reset(0.0, psi);
  while (est.nextBoundary() <= t_run) est.startNextInterval(psi);
  psi << 6.0, 0.1;
  s << 1e-3;
  double t = t_run;
  for (auto _ : st) {
    est.estimate(t, psi, lam);
    est.regressorTransposeTimes(t, s, w);
    psi += 1e-6 * w;
    benchmark::DoNotOptimize(lam.data());
    benchmark::DoNotOptimize(psi.data());
  }
  st.SetLabel("t = " + std::to_string(st.range(0)) + " s");
}
BENCHMARK(BM_TaylorUpdate)->Arg(1)->Arg(1000);

// The whole controller update at t = 1 s and t = 1000 s (Taylor interval 2 against 2500).
void BM_SampledUpdateAtTime(benchmark::State& st) {
  auto sc = paper();
  auto c = sc->makeController();
  auto refgen = sc->makeReference();
  SampledController s(*c, 1e-3);
  Reference ref = sc->ref_template;
  Eigen::VectorXd q = sc->q0, qd = sc->qd0, tau(2);
  const double t_run = static_cast<double>(st.range(0));
  // reach the time through the scheduled events, as a run would
  for (double t = 0.0; t < t_run; t += 0.4) s.update(t, q, qd, ref, tau);
  refgen->evaluate(t_run, ref);
  double t = t_run;
  for (auto _ : st) {
    s.update(t, q, qd, ref, tau);
    benchmark::DoNotOptimize(tau.data());
    t += 1e-7;
  }
  st.SetLabel("t = " + std::to_string(st.range(0)) + " s");
}
BENCHMARK(BM_SampledUpdateAtTime)->Arg(1)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();

// Benchmarks of the core: one sampled controller update (two-link and iiwa), whole 20 s paper runs
// in both modes, the reference and the KKT solve, and the Taylor estimator early and late in a run
// (the sensorless kernels: sensorless_kernels.cpp; the composite metric: composite_metric.cpp).
#include <benchmark/benchmark.h>

#include "apfc/control/paper_controller.hpp"
#include "apfc/estimation/taylor_estimator.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/sim/analytic_plant.hpp"
#include "apfc/trajectory/constrained_reference.hpp"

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
// included (BM_CompositeMetric below times it alone); Args 4 and 5: Arg 1 with
// controller.natural.step = retraction, and with natural.metric_every = 10.
// law: the Arg above; decimation > 1: the composite filter at that many ms
// (controller.composite.filter_period)
void iiwaUpdates(benchmark::State& st, int law, int decimation) {
  static const char* const kFile[6] = {"/scenarios/iiwa14_table.yaml",
                                       "/scenarios/iiwa14_table_sensorless.yaml",
                                       "/scenarios/iiwa14_table_sensorless_hand.yaml",
                                       "/scenarios/iiwa14_table_sensorless.yaml",
                                       "/scenarios/iiwa14_table_sensorless.yaml",
                                       "/scenarios/iiwa14_table_sensorless.yaml"};
  std::vector<std::string> sets;
  if (law == 3) sets.push_back("controller.composite.metric=plain");
  // Arg 4: Arg 1 with the retraction step; Arg 5: and D_e on every tenth refresh
  if (law >= 4) sets.push_back("controller.natural.step=retraction");
  if (law == 5) sets.push_back("controller.natural.metric_every=10");
  if (decimation > 1)
    sets.push_back("controller.composite.filter_period=" + std::to_string(decimation * 1e-3));
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + kFile[law], sets);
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
  static const char* const kLabel[6] = {
      "paper law",
      "sensorless, natural composite, least squares",
      "sensorless, composite (hand file)",
      "sensorless, natural composite, plain",
      "sensorless, natural composite, retraction",
      "sensorless, natural composite, retraction, metric_every 10"};
  st.SetLabel(kLabel[law]);
}

void BM_SampledUpdate_Iiwa14(benchmark::State& st) { iiwaUpdates(st, int(st.range(0)), 1); }
BENCHMARK(BM_SampledUpdate_Iiwa14)->DenseRange(0, 5)->ArgName("sensorless");

// The composite laws (Args 1-3 above) with the tangent filter at k ms (docs/performance.md,
// eleventh round): its kinematics and columns every k-th sample, its outputs held between.
void BM_SampledUpdate_Iiwa14_Filter(benchmark::State& st) {
  iiwaUpdates(st, int(st.range(0)), int(st.range(1)));
}
// A fixed count of samples (2 s of the loop), so that callgrind's instructions per update (taken
// under a load that stretches the wall time) average the same phases of the 10 ms record and the
// filter's period in every case; k = 1 is the Arg above's update.
BENCHMARK(BM_SampledUpdate_Iiwa14_Filter)
    ->ArgsProduct({{1, 2, 3}, {1, 2, 5, 10}})
    ->ArgNames({"sensorless", "k"})
    ->Iterations(2000);

#endif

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
// two-link on its table in scalars (second Arg 1; its general path the fixed-size one), the
// fixed-maximum-size workspace (2) and the dynamic-size one (0, the baseline). The time
// moves by 1e-12 s per call, so that the kept last solve is never reused.
void BM_ConstrainedDynamicsSolve_TwoLink(benchmark::State& st) {
  auto sc = paper();
  DynamicsOptions o;
  o.fixed_size = st.range(1) >= 1;
  o.closed_form_two_link = st.range(1) == 1;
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
              (dyn.twoLinkTable() ? ", two-link in scalars"
               : dyn.fixedSize()  ? ", fixed-size"
                                  : ", dynamic-size (baseline)"));
}
BENCHMARK(BM_ConstrainedDynamicsSolve_TwoLink)
    ->ArgsProduct({{0, 1}, {1, 2, 0}})
    ->ArgNames({"general", "fixed"});

// The whole 20 s paper run, sampled at 1 kHz, the plant by RK4 at `dt` (1 ms: one step a sample),
// with the plant's two-link-on-table solve in scalars (second Arg 1), the fixed-size workspace
// (2, the baseline) or the dynamic-size one (0, the baseline).
void BM_PaperRun_Sampled1kHz(benchmark::State& st) {
  const double dt = st.range(0) == 0 ? 1e-3 : 1e-4;
  auto sc = paper({"simulation.mode=sampled", "simulation.dt=" + std::to_string(dt)});
  sc->dynamics.fixed_size = st.range(1) >= 1;
  sc->dynamics.closed_form_two_link = st.range(1) == 1;
  for (auto _ : st) {
    RunOutput out = runScenario(*sc);
    if (!out.result.ok()) st.SkipWithError(out.result.message.c_str());
    benchmark::DoNotOptimize(out.result.log.numRows());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(20.0, benchmark::Counter::kIsIterationInvariantRate);
  static const char* const plant[] = {", dynamic-size plant (baseline)", ", two-link in scalars",
                                      ", fixed-size plant (baseline)"};
  st.SetLabel(std::string(st.range(0) == 0 ? "plant dt 1 ms" : "plant dt 0.1 ms") +
              plant[st.range(1)]);
}
BENCHMARK(BM_PaperRun_Sampled1kHz)
    ->ArgsProduct({{0, 1}, {1, 2, 0}})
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

// Real-time factor (simulated seconds per wall-clock second) of the paper scenario, 20 s sampled at
// 1 kHz with the paper controller in the loop, on the MuJoCo two-link (unilateral table: Euler and
// RK4; bilateral plane) beside the analytic plant (AnalyticPlant: RK4 at 1e-4 s, projected), all
// with MuJoCo's and apfc's integrators at the same 1e-4 s step. Each iteration is one whole run,
// five repetitions, medians reported: real_time_factor = 20 s / wall time, real_time_factor_cpu =
// 20 s / process CPU time (the same on an idle machine; the CPU one is robust to a loaded one).
// Plus the per-sample cost of the MuJoCo plant alone (advance of 1 ms = 10 mj_step, and
// multipliers = one mj_forward). And the same for the iiwa14 table scenario (8 s, 7 joints).
#include <benchmark/benchmark.h>

#include <ctime>

#include "apfc/mujoco/mujoco_plant.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/sim/analytic_plant.hpp"

using namespace apfc;

namespace {

std::unique_ptr<Scenario> paperSampled() {
  return loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/paper_2link.yaml",
                      {"simulation.mode=sampled"});
}

MujocoPlantOptions twoLink(bool bilateral) {
  MujocoPlantOptions o;
  o.model =
      std::string(APFC_MODELS_DIR) + (bilateral ? "/two_link_bilateral.xml" : "/two_link.xml");
  if (bilateral) o.equality = "plane";
  return o;
}

// Whole runs of simulateSampled on plant; the counter is simulated time per wall time. The
// reference is built once (the iiwa's inverse kinematics is solved before a run, not in it).
void runLoop(benchmark::State& st, const Scenario& sc, Plant& plant) {
  auto reference = sc.makeReference();
  const std::clock_t cpu0 = std::clock();
  for (auto _ : st) {
    auto controller = sc.makeController();
    const SimulationResult r =
        simulateSampled(plant, *controller, *reference, sc.ref_template, sc.q0, sc.qd0, sc.sim);
    if (!r.ok()) {
      st.SkipWithError(r.message.c_str());
      break;
    }
    benchmark::DoNotOptimize(r.log.numRows());
  }
  const double simulated = sc.sim.duration * static_cast<double>(st.iterations());
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  st.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  st.counters["real_time_factor_cpu"] = cpu > 0.0 ? simulated / cpu : 0.0;
}

// one 20 s run per iteration, five repetitions, medians
void wholeRuns(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true);
  b->UseRealTime();
}

void BM_RealTimeFactor_Mujoco_Euler(benchmark::State& st) {
  auto sc = paperSampled();
  MujocoPlant plant(twoLink(false), sc->constraint.get());
  runLoop(st, *sc, plant);
}
BENCHMARK(BM_RealTimeFactor_Mujoco_Euler)->Apply(wholeRuns);

void BM_RealTimeFactor_Mujoco_Rk4(benchmark::State& st) {
  auto sc = paperSampled();
  MujocoPlantOptions o = twoLink(false);
  o.integrator = MujocoPlantOptions::Integrator::Rk4;
  MujocoPlant plant(o, sc->constraint.get());
  runLoop(st, *sc, plant);
}
BENCHMARK(BM_RealTimeFactor_Mujoco_Rk4)->Apply(wholeRuns);

void BM_RealTimeFactor_MujocoBilateral_Rk4(benchmark::State& st) {
  auto sc = paperSampled();
  MujocoPlant plant(twoLink(true), sc->constraint.get());
  runLoop(st, *sc, plant);
}
BENCHMARK(BM_RealTimeFactor_MujocoBilateral_Rk4)->Apply(wholeRuns);

void BM_RealTimeFactor_Analytic_Rk4(benchmark::State& st) {
  auto sc = paperSampled();
  auto dyn = sc->makeDynamics();
  AnalyticPlant plant(*dyn, sc->sim.integrator, sc->sim.project);
  runLoop(st, *sc, plant);
}
BENCHMARK(BM_RealTimeFactor_Analytic_Rk4)->Apply(wholeRuns);

// The iiwa14 scenarios: 8 s at 1 kHz, the paper's law with 7 joints, on MuJoCo
// (scenarios/iiwa14_table_mujoco.yaml) and on the analytic plant (iiwa14_table.yaml, sampled).
void BM_RealTimeFactor_Iiwa_Mujoco_Euler(benchmark::State& st) {
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table_mujoco.yaml");
  MujocoPlant plant(*sc->mujoco, sc->constraint.get());
  runLoop(st, *sc, plant);
}
BENCHMARK(BM_RealTimeFactor_Iiwa_Mujoco_Euler)->Apply(wholeRuns);

void BM_RealTimeFactor_Iiwa_Analytic_Rk4(benchmark::State& st) {
  auto sc = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/iiwa14_table.yaml",
                         {"simulation.mode=sampled"});
  auto dyn = sc->makeDynamics();
  AnalyticPlant plant(*dyn, sc->sim.integrator, sc->sim.project);
  runLoop(st, *sc, plant);
}
BENCHMARK(BM_RealTimeFactor_Iiwa_Analytic_Rk4)->Apply(wholeRuns);

// One control sample of the plant alone: 1 ms with the tool pressed on the table.
void BM_MujocoAdvance1ms(benchmark::State& st) {
  MujocoPlant plant(twoLink(st.range(0) != 0));
  const Eigen::Vector2d q0(0.1, -0.2), tau(11.94, 5.97);  // about J^T 6 N at q0
  plant.reset(0.0, q0, Eigen::Vector2d::Zero());
  long k = 0;
  for (auto _ : st) {
    if (++k % 1000 == 0) plant.reset(0.0, q0, Eigen::Vector2d::Zero());
    plant.advance(1e-3, tau);
    benchmark::DoNotOptimize(plant.q().data());
  }
}
BENCHMARK(BM_MujocoAdvance1ms)->Arg(0)->Arg(1)->ArgName("bilateral");

void BM_MujocoMultipliers(benchmark::State& st) {
  MujocoPlant plant(twoLink(st.range(0) != 0));
  const Eigen::Vector2d q0(0.1, -0.2), tau(11.94, 5.97);
  plant.reset(0.0, q0, Eigen::Vector2d::Zero());
  plant.advance(1e-3, tau);
  Vector lambda(1);
  for (auto _ : st) {
    plant.multipliers(tau, lambda);
    benchmark::DoNotOptimize(lambda.data());
  }
}
BENCHMARK(BM_MujocoMultipliers)->Arg(0)->Arg(1)->ArgName("bilateral");

}  // namespace

BENCHMARK_MAIN();

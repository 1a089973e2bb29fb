// bench_rbd's kernels of the composite law's filter: the momentum and bias regressors Phi, Xi
// (rbd/momentum_regressor.hpp) beside their previous route, on the iiwa14 and on planar chains,
// and the filter's whole evaluate() on the iiwa.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/adaptation.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/momentum_regressor.hpp"
#include "bench_fixture.hpp"
#include "momentum_regressor_previous.hpp"

namespace {

using apfc::rbd::Chain;
using apfc::rbd::bench::Fixture;
using apfc::rbd::bench::iiwa;
using apfc::rbd::bench::kStates;
using apfc::rbd::bench::planar;

// Phi and Xi (n x 10 n) of the chain at the fixture's states: the structure-of-arrays kernel
// (previous = false) or the row-at-a-time route it replaced (the baseline).
void runMomentum(benchmark::State& state, Fixture& f, bool previous) {
  const int n = f.chain.nq();
  Eigen::MatrixXd Phi(n, 10 * n), Xi(n, 10 * n);
  int s = 0;
  for (auto _ : state) {
    if (previous) {
      apfc::rbd::bench::momentumRegressorsPrevious(f.chain, f.data, f.q[s], f.qd[s], f.gravity, Phi,
                                                   Xi);
    } else {
      apfc::rbd::momentumRegressors(f.chain, f.data, f.q[s], f.qd[s], f.gravity, Phi, Xi);
    }
    benchmark::DoNotOptimize(Phi.data());
    benchmark::DoNotOptimize(Xi.data());
    s = (s + 1) % kStates;
  }
}
void BM_apfc_iiwa_momentum_regressors(benchmark::State& st) { runMomentum(st, iiwa(), false); }
void BM_apfc_iiwa_momentum_regressors_previous_baseline(benchmark::State& st) {
  runMomentum(st, iiwa(), true);
}
BENCHMARK(BM_apfc_iiwa_momentum_regressors);
BENCHMARK(BM_apfc_iiwa_momentum_regressors_previous_baseline);
void BM_apfc_planar_momentum_regressors(benchmark::State& st) {
  runMomentum(st, planar(static_cast<int>(st.range(0))), false);
}
void BM_apfc_planar_momentum_regressors_previous_baseline(benchmark::State& st) {
  runMomentum(st, planar(static_cast<int>(st.range(0))), true);
}
BENCHMARK(BM_apfc_planar_momentum_regressors)->DenseRange(2, 12, 5);
BENCHMARK(BM_apfc_planar_momentum_regressors_previous_baseline)->DenseRange(2, 12, 5);

// The composite law's momentum and bias regressors Phi, Xi (base parameters): one pass
// (ChainRobotModel::momentumRegressors) against the generic route of n + 2 regressor() calls, the
// route TangentPredictionFilter takes for a model that is not a chain (the baseline).
struct MomentumFixture {
  MomentumFixture() : robot(std::make_shared<const Chain>(iiwa().chain), iiwa().gravity, base()) {}
  static apfc::rbd::ChainRobotModelOptions base() {
    apfc::rbd::ChainRobotModelOptions options;
    options.parameterisation = apfc::rbd::Parameterisation::Base;
    return options;
  }
  apfc::rbd::ChainRobotModel robot;
};

// The same model behind the plain RobotModel interface: TangentPredictionFilter's generic route.
class GenericRoute final : public apfc::RobotModel {
 public:
  explicit GenericRoute(const apfc::RobotModel& m) : m_(m) {}
  int nq() const override { return m_.nq(); }
  int numParameters() const override { return m_.numParameters(); }
  const apfc::Vector& parameters() const override { return m_.parameters(); }
  std::vector<std::string> parameterNames() const override { return m_.parameterNames(); }
  std::unique_ptr<apfc::RobotData> createData() const override { return m_.createData(); }
  void mass(const apfc::VectorCRef& th, const apfc::VectorCRef& q, apfc::RobotData& d,
            apfc::MatrixRef M) const override {
    m_.mass(th, q, d, M);
  }
  void coriolis(const apfc::VectorCRef& th, const apfc::VectorCRef& q, const apfc::VectorCRef& qd,
                apfc::RobotData& d, apfc::MatrixRef C) const override {
    m_.coriolis(th, q, qd, d, C);
  }
  void gravity(const apfc::VectorCRef& th, const apfc::VectorCRef& q, apfc::RobotData& d,
               apfc::VectorRef G) const override {
    m_.gravity(th, q, d, G);
  }
  void regressor(const apfc::VectorCRef& q, const apfc::VectorCRef& qd,
                 const apfc::VectorCRef& qr_d, const apfc::VectorCRef& qr_dd, apfc::RobotData& d,
                 apfc::MatrixRef Y) const override {
    m_.regressor(q, qd, qr_d, qr_dd, d, Y);
  }

 private:
  const apfc::RobotModel& m_;
};

void BM_apfc_iiwa_model_base_momentum_regressors(benchmark::State& state) {
  Fixture& f = iiwa();
  MomentumFixture m;
  auto data = m.robot.createData();
  Eigen::MatrixXd Phi(m.robot.nq(), m.robot.numParameters()), Xi = Phi;
  int s = 0;
  for (auto _ : state) {
    m.robot.momentumRegressors(f.q[s], f.qd[s], *data, Phi, Xi);
    benchmark::DoNotOptimize(Xi.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_apfc_iiwa_model_base_momentum_regressors);

// TangentPredictionFilter::evaluate on a plane (the composite law's per-sample kernel): Arg 1 the
// one-pass regressors, Arg 0 the generic route through the plain interface (baseline).
void BM_apfc_iiwa_tangent_prediction_filter(benchmark::State& state) {
  Fixture& f = iiwa();
  MomentumFixture m;
  const GenericRoute generic(m.robot);
  const apfc::RobotModel& model =
      state.range(0) == 1 ? static_cast<const apfc::RobotModel&>(m.robot) : generic;
  const apfc::TaskPlaneConstraint plane(std::make_shared<const Chain>(f.chain),
                                        Eigen::Vector3d(0.0, 0.0, -1.0), -0.3);
  apfc::TangentPredictionFilter tpf(model, plane, 10.0);
  const int n = model.nq(), l = model.numParameters();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(tpf.stateSize()), xdot = x, tf(n);
  Eigen::MatrixXd Yf(n, l);
  int s = 0;
  for (auto _ : state) {
    if (tpf.evaluate(f.q[s], f.qd[s], f.qdd[s], x, Yf, tf, xdot) != apfc::Status::Ok) {
      state.SkipWithError("singular constraint");
      break;
    }
    benchmark::DoNotOptimize(xdot.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_apfc_iiwa_tangent_prediction_filter)->Arg(1)->Arg(0)->ArgName("one_pass");
}  // namespace

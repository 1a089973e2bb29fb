// Rigid-body dynamics timings: apfc's recursions on the KUKA iiwa14 side by side with orocos-KDL
// (ChainDynParam, ChainIdSolver_RNE) on the same URDF, and apfc on planar chains of n = 2..12.
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true (medians count).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "apfc/constraint/task_plane.hpp"
#include "apfc/control/adaptation.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/regressor.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#include "regressor_previous.hpp"
#include "rnea_previous.hpp"

#ifdef APFC_BENCH_WITH_KDL
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif

namespace {

using apfc::rbd::Chain;
using apfc::rbd::ChainData;

constexpr int kStates = 16;  // states cycled through, the same for every library

// A chain and a fixed set of seeded random states.
struct Fixture {
  explicit Fixture(Chain c) : chain(std::move(c)), data(chain) {
    const int n = chain.nq();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int s = 0; s < kStates; ++s) {
      Eigen::VectorXd x(4 * n);
      for (int k = 0; k < 4 * n; ++k) x(k) = 2.0 * u(rng);
      q.push_back(x.segment(0, n));
      qd.push_back(x.segment(n, n));
      qr_d.push_back(x.segment(2 * n, n));
      qdd.push_back(x.segment(3 * n, n));
    }
    tau.resize(n);
    M.resize(n, n);
    C.resize(n, n);
    Y.resize(n, 10 * n);
  }
  Chain chain;
  ChainData data;
  std::vector<Eigen::VectorXd> q, qd, qr_d, qdd;
  Eigen::VectorXd tau;
  Eigen::MatrixXd M, C, Y;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
};

Fixture& iiwa() {
  static Fixture f(apfc::urdf::loadChainFromUrdf(APFC_MODELS_DIR "/iiwa14.urdf"));
  return f;
}

// Planar nR arm: joints about z, links of 0.5 m along x, uniform rods of 1 kg.
Chain planarChain(int n) {
  std::vector<apfc::rbd::Joint> joints(static_cast<std::size_t>(n));
  std::vector<apfc::rbd::Body> bodies(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& j = joints[static_cast<std::size_t>(i)];
    j.name = "joint" + std::to_string(i + 1);
    j.placement.p = Eigen::Vector3d(i == 0 ? 0.0 : 0.5, 0.0, 0.0);
    auto& b = bodies[static_cast<std::size_t>(i)];
    b.mass = 1.0;
    b.com = Eigen::Vector3d(0.25, 0.0, 0.0);
    b.inertia = Eigen::Vector3d(1e-4, 0.25 / 12.0, 0.25 / 12.0).asDiagonal();
  }
  apfc::rbd::Pose tip;
  tip.p = Eigen::Vector3d(0.5, 0.0, 0.0);
  return Chain(joints, bodies, tip);
}

Fixture& planar(int n) {
  static std::vector<std::unique_ptr<Fixture>> fixtures(13);
  auto& f = fixtures[static_cast<std::size_t>(n)];
  if (!f) f = std::make_unique<Fixture>(planarChain(n));
  return *f;
}

// ---- apfc routines, on any fixture
void runCrba(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::crba(f.chain, f.data, f.chain.inertialParameters(), f.q[s], f.M);
    benchmark::DoNotOptimize(f.M.data());
    s = (s + 1) % kStates;
  }
}
void runBias(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::nonLinearEffects(f.chain, f.data, f.chain.inertialParameters(), f.q[s], f.qd[s],
                                f.gravity, f.tau);
    benchmark::DoNotOptimize(f.tau.data());
    s = (s + 1) % kStates;
  }
}
void runRnea(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::rnea(f.chain, f.data, f.chain.inertialParameters(), f.q[s], f.qd[s], f.qdd[s],
                    f.gravity, f.tau);
    benchmark::DoNotOptimize(f.tau.data());
    s = (s + 1) % kStates;
  }
}
void runCoriolis(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::coriolisMatrix(f.chain, f.data, f.chain.inertialParameters(), f.q[s], f.qd[s], f.C);
    benchmark::DoNotOptimize(f.C.data());
    s = (s + 1) % kStates;
  }
}
void runRegressor(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::jointTorqueRegressor(f.chain, f.data, f.q[s], f.qd[s], f.qr_d[s], f.qdd[s],
                                    f.gravity, f.Y);
    benchmark::DoNotOptimize(f.Y.data());
    s = (s + 1) % kStates;
  }
}

// the previous RNEA (generic Motion / Force pass), the baseline of runRnea
void runRneaPrevious(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::bench::rneaPrevious(f.chain, f.data, f.chain.inertialParameters(), f.q[s], f.qd[s],
                                   f.qdd[s], f.gravity, f.tau);
    benchmark::DoNotOptimize(f.tau.data());
    s = (s + 1) % kStates;
  }
}
// the previous one-pass regressor (carried axes as Motion pairs, one row at a time), the baseline
// of runRegressor
void runRegressorPrevious(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::bench::jointTorqueRegressorPrevious(f.chain, f.data, f.q[s], f.qd[s], f.qr_d[s],
                                                   f.qdd[s], f.gravity, f.Y);
    benchmark::DoNotOptimize(f.Y.data());
    s = (s + 1) % kStates;
  }
}
// the regressor before that (blockwise products with the full A_i), a second baseline
void runRegressorBlockwise(benchmark::State& state, Fixture& f) {
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::jointTorqueRegressorBlockwise(f.chain, f.data, f.q[s], f.qd[s], f.qr_d[s], f.qdd[s],
                                             f.gravity, f.Y);
    benchmark::DoNotOptimize(f.Y.data());
    s = (s + 1) % kStates;
  }
}

void BM_apfc_iiwa_M_crba(benchmark::State& st) { runCrba(st, iiwa()); }
void BM_apfc_iiwa_Cqd_plus_G(benchmark::State& st) { runBias(st, iiwa()); }
void BM_apfc_iiwa_rnea(benchmark::State& st) { runRnea(st, iiwa()); }
void BM_apfc_iiwa_rnea_previous_baseline(benchmark::State& st) { runRneaPrevious(st, iiwa()); }
void BM_apfc_iiwa_coriolis_matrix(benchmark::State& st) { runCoriolis(st, iiwa()); }
void BM_apfc_iiwa_regressor(benchmark::State& st) { runRegressor(st, iiwa()); }
void BM_apfc_iiwa_regressor_previous_baseline(benchmark::State& st) {
  runRegressorPrevious(st, iiwa());
}
void BM_apfc_iiwa_regressor_blockwise_baseline(benchmark::State& st) {
  runRegressorBlockwise(st, iiwa());
}
BENCHMARK(BM_apfc_iiwa_M_crba);
BENCHMARK(BM_apfc_iiwa_Cqd_plus_G);
BENCHMARK(BM_apfc_iiwa_rnea);
BENCHMARK(BM_apfc_iiwa_rnea_previous_baseline);
BENCHMARK(BM_apfc_iiwa_coriolis_matrix);
BENCHMARK(BM_apfc_iiwa_regressor);
BENCHMARK(BM_apfc_iiwa_regressor_previous_baseline);
BENCHMARK(BM_apfc_iiwa_regressor_blockwise_baseline);

// the RobotModel interface in the base parameterisation (a controller's view)
void BM_apfc_iiwa_model_base_regressor(benchmark::State& state) {
  Fixture& f = iiwa();
  apfc::rbd::ChainRobotModelOptions options;
  options.parameterisation = apfc::rbd::Parameterisation::Base;
  const apfc::rbd::ChainRobotModel robot(std::make_shared<const Chain>(f.chain), f.gravity,
                                         options);
  auto data = robot.createData();
  Eigen::MatrixXd Y(robot.nq(), robot.numParameters());
  int s = 0;
  for (auto _ : state) {
    robot.regressor(f.q[s], f.qd[s], f.qr_d[s], f.qdd[s], *data, Y);
    benchmark::DoNotOptimize(Y.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_apfc_iiwa_model_base_regressor);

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

#ifdef APFC_BENCH_WITH_KDL
// KDL on the same URDF and the same states
struct KdlFixture {
  KdlFixture() {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(APFC_MODELS_DIR "/iiwa14.urdf", tree) ||
        !tree.getChain("base", "iiwa_link_ee", chain)) {
      throw std::runtime_error("bench_rbd: KDL could not load iiwa14.urdf");
    }
    const KDL::Vector g(0.0, 0.0, -9.81);
    dyn = std::make_unique<KDL::ChainDynParam>(chain, g);
    id = std::make_unique<KDL::ChainIdSolver_RNE>(chain, g);
    const unsigned n = chain.getNrOfJoints();
    for (int s = 0; s < kStates; ++s) {
      KDL::JntArray a(n), b(n), c(n);
      a.data = iiwa().q[static_cast<std::size_t>(s)];
      b.data = iiwa().qd[static_cast<std::size_t>(s)];
      c.data = iiwa().qdd[static_cast<std::size_t>(s)];
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
    }
    M = KDL::JntSpaceInertiaMatrix(n);
    cor = KDL::JntArray(n);
    grav = KDL::JntArray(n);
    tau = KDL::JntArray(n);
    wrenches.assign(chain.getNrOfSegments(), KDL::Wrench::Zero());
  }
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainDynParam> dyn;
  std::unique_ptr<KDL::ChainIdSolver_RNE> id;
  std::vector<KDL::JntArray> q, qd, qdd;
  KDL::JntSpaceInertiaMatrix M;
  KDL::JntArray cor, grav, tau;
  KDL::Wrenches wrenches;
};

KdlFixture& kdl() {
  static KdlFixture f;
  return f;
}

void BM_kdl_iiwa_M_JntToMass(benchmark::State& state) {
  KdlFixture& k = kdl();
  int s = 0;
  for (auto _ : state) {
    k.dyn->JntToMass(k.q[static_cast<std::size_t>(s)], k.M);
    benchmark::DoNotOptimize(k.M.data.data());
    s = (s + 1) % kStates;
  }
}
void BM_kdl_iiwa_Cqd_plus_G_JntToCoriolis_JntToGravity(benchmark::State& state) {
  KdlFixture& k = kdl();
  int s = 0;
  for (auto _ : state) {
    k.dyn->JntToCoriolis(k.q[static_cast<std::size_t>(s)], k.qd[static_cast<std::size_t>(s)],
                         k.cor);
    k.dyn->JntToGravity(k.q[static_cast<std::size_t>(s)], k.grav);
    benchmark::DoNotOptimize(k.cor.data.data());
    benchmark::DoNotOptimize(k.grav.data.data());
    s = (s + 1) % kStates;
  }
}
void BM_kdl_iiwa_rnea_ChainIdSolver_RNE(benchmark::State& state) {
  KdlFixture& k = kdl();
  int s = 0;
  for (auto _ : state) {
    const auto us = static_cast<std::size_t>(s);
    k.id->CartToJnt(k.q[us], k.qd[us], k.qdd[us], k.wrenches, k.tau);
    benchmark::DoNotOptimize(k.tau.data.data());
    s = (s + 1) % kStates;
  }
}
BENCHMARK(BM_kdl_iiwa_M_JntToMass);
BENCHMARK(BM_kdl_iiwa_Cqd_plus_G_JntToCoriolis_JntToGravity);
BENCHMARK(BM_kdl_iiwa_rnea_ChainIdSolver_RNE);
#endif

// ---- scaling with n on planar chains
void BM_apfc_planar_rnea(benchmark::State& st) {
  runRnea(st, planar(static_cast<int>(st.range(0))));
}
void BM_apfc_planar_crba(benchmark::State& st) {
  runCrba(st, planar(static_cast<int>(st.range(0))));
}
void BM_apfc_planar_regressor(benchmark::State& st) {
  runRegressor(st, planar(static_cast<int>(st.range(0))));
}
BENCHMARK(BM_apfc_planar_rnea)->DenseRange(2, 12);
BENCHMARK(BM_apfc_planar_crba)->DenseRange(2, 12);
void BM_apfc_planar_regressor_previous_baseline(benchmark::State& st) {
  runRegressorPrevious(st, planar(static_cast<int>(st.range(0))));
}
void BM_apfc_planar_regressor_blockwise_baseline(benchmark::State& st) {
  runRegressorBlockwise(st, planar(static_cast<int>(st.range(0))));
}
BENCHMARK(BM_apfc_planar_regressor)->DenseRange(2, 12);
BENCHMARK(BM_apfc_planar_regressor_previous_baseline)->DenseRange(2, 12);
BENCHMARK(BM_apfc_planar_regressor_blockwise_baseline)->DenseRange(2, 12);

}  // namespace

BENCHMARK_MAIN();

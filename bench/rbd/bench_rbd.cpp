// Rigid-body dynamics timings: apfc's recursions on the KUKA iiwa14 side by side with orocos-KDL
// (ChainDynParam, ChainIdSolver_RNE) on the same URDF, and apfc on planar chains of n = 2..16.
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true (medians count).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/model/rbd/coriolis.hpp"
#include "apfc/model/rbd/crba.hpp"
#include "apfc/model/rbd/regressor.hpp"
#include "apfc/model/rbd/rnea.hpp"
#include "apfc/model/rbd/slotine_li_products.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#include "bench_fixture.hpp"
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
using apfc::rbd::bench::Fixture;
using apfc::rbd::bench::iiwa;
using apfc::rbd::bench::kStates;
using apfc::rbd::bench::planar;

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
// the previous one-pass regressor (axes carried body by body, contracted in body coordinates), the
// baseline of runRegressor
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

// the gradient law's two products Y theta and Y^T s (slotine_li_products.hpp) against their
// baseline, the regressor and the two gemvs, in the full layout (the kernel) and through the
// RobotModel interface in the base parameterisation (the paper law's call; the baseline is
// RobotModel's default route)
void BM_apfc_iiwa_products_slotine_li(benchmark::State& state) {
  Fixture& f = iiwa();
  const int n = f.chain.nq();
  Eigen::VectorXd Ypi(n), Yts(10 * n);
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::slotineLiProducts(f.chain, f.data, f.chain.inertialParameters(), f.q[s], f.qd[s],
                                 f.qr_d[s], f.qdd[s], f.qd[s], f.gravity, Ypi, Yts);
    benchmark::DoNotOptimize(Ypi.data());
    benchmark::DoNotOptimize(Yts.data());
    s = (s + 1) % kStates;
  }
}
void BM_apfc_iiwa_products_regressor_and_gemvs_baseline(benchmark::State& state) {
  Fixture& f = iiwa();
  const int n = f.chain.nq();
  Eigen::VectorXd Ypi(n), Yts(10 * n);
  int s = 0;
  for (auto _ : state) {
    apfc::rbd::jointTorqueRegressor(f.chain, f.data, f.q[s], f.qd[s], f.qr_d[s], f.qdd[s],
                                    f.gravity, f.Y);
    Ypi.noalias() = f.Y * f.chain.inertialParameters();
    Yts.noalias() = f.Y.transpose() * f.qd[s];
    benchmark::DoNotOptimize(Ypi.data());
    benchmark::DoNotOptimize(Yts.data());
    s = (s + 1) % kStates;
  }
}
void runModelBaseProducts(benchmark::State& state, bool regressor_route) {
  Fixture& f = iiwa();
  apfc::rbd::ChainRobotModelOptions options;
  options.parameterisation = apfc::rbd::Parameterisation::Base;
  const apfc::rbd::ChainRobotModel robot(std::make_shared<const Chain>(f.chain), f.gravity,
                                         options);
  auto data = robot.createData();
  Eigen::MatrixXd Y(robot.nq(), robot.numParameters());
  Eigen::VectorXd Yth(robot.nq()), Yts(robot.numParameters());
  const apfc::Vector& theta = robot.parameters();
  int s = 0;
  for (auto _ : state) {
    if (regressor_route)
      robot.RobotModel::regressorProducts(f.q[s], f.qd[s], f.qr_d[s], f.qdd[s], theta, f.qd[s],
                                          *data, Y, Yth, Yts);
    else
      robot.regressorProducts(f.q[s], f.qd[s], f.qr_d[s], f.qdd[s], theta, f.qd[s], *data, Y, Yth,
                              Yts);
    benchmark::DoNotOptimize(Yth.data());
    benchmark::DoNotOptimize(Yts.data());
    s = (s + 1) % kStates;
  }
}
void BM_apfc_iiwa_model_base_products(benchmark::State& st) { runModelBaseProducts(st, false); }
void BM_apfc_iiwa_model_base_products_regressor_baseline(benchmark::State& st) {
  runModelBaseProducts(st, true);
}
BENCHMARK(BM_apfc_iiwa_products_slotine_li);
BENCHMARK(BM_apfc_iiwa_products_regressor_and_gemvs_baseline);
BENCHMARK(BM_apfc_iiwa_model_base_products);
BENCHMARK(BM_apfc_iiwa_model_base_products_regressor_baseline);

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
BENCHMARK(BM_apfc_planar_rnea)->DenseRange(2, 16);
BENCHMARK(BM_apfc_planar_crba)->DenseRange(2, 16);
void BM_apfc_planar_regressor_previous_baseline(benchmark::State& st) {
  runRegressorPrevious(st, planar(static_cast<int>(st.range(0))));
}
void BM_apfc_planar_regressor_blockwise_baseline(benchmark::State& st) {
  runRegressorBlockwise(st, planar(static_cast<int>(st.range(0))));
}
BENCHMARK(BM_apfc_planar_regressor)->DenseRange(2, 16);
BENCHMARK(BM_apfc_planar_regressor_previous_baseline)->DenseRange(2, 16);
BENCHMARK(BM_apfc_planar_regressor_blockwise_baseline)->DenseRange(2, 16);

}  // namespace

BENCHMARK_MAIN();

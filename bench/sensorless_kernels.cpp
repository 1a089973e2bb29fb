// bench_core's entries for the sensorless law's kernels on the iiwa's sizes, each beside the route
// it replaced (the baseline): the constraint's Jdot, the model multiplier's affine estimate, the
// composite filter's evaluate, its projected regressors and the natural law's pseudo-inertia step.
#include <benchmark/benchmark.h>

#include "apfc/constraint/jacobian_rate.hpp"
#include "apfc/control/adaptation.hpp"
#include "apfc/control/projected_regressors.hpp"
#include "apfc/control/pseudo_inertia_step.hpp"
#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/model/rbd/pseudo_inertia.hpp"
#include "apfc/scenario/scenario.hpp"
#include "pseudo_inertia_step_previous.hpp"

using namespace apfc;

namespace {

#ifdef APFC_HAVE_URDF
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

}  // namespace

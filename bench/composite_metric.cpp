// bench_core's entries for the composite term's metric (control/composite_metric.hpp).
#include "apfc/control/composite_metric.hpp"

#include <benchmark/benchmark.h>

#include <random>

namespace apfc {
namespace {

// The composite term's metric at the iiwa's size (l = 70, n = 7, a random Y_f and D_e): Arg 0 one
// refresh (the record and the factorisation, once in ten samples), Arg 1 the same with P formed
// from the factor (the previous route, the baseline), Arg 2 one sample's P v by the factor's
// solves written out, Arg 3 by a product with the formed P (the previous route), Arg 4 by Eigen's
// blocked triangular solves on a factor of the same size (the previous route).
void BM_CompositeMetric(benchmark::State& st) {
  constexpr int l = 70, n = 7;
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  const Matrix Yf = Matrix::NullaryExpr(n, l, [&] { return nd(gen); });
  const Matrix B = Matrix::NullaryExpr(l, l, [&] { return nd(gen); });
  const Matrix De = B * B.transpose() / l + Matrix::Identity(l, l);
  CompositeMetric m(l, 2.0, 0.05, 1e-3);
  m.reset(0.0);
  m.record(0.0, Yf);
  m.refresh(De);
  const Eigen::LLT<Matrix> factor(De);
  Matrix P = Matrix::Identity(l, l);
  factor.solveInPlace(P);
  Vector v = Vector::NullaryExpr(l, [&] { return nd(gen); }), pv(l);
  double t = 0.01;
  for (auto _ : st) {
    if (st.range(0) <= 1) {
      m.record(t, Yf);
      t += 0.01;
      benchmark::DoNotOptimize(m.refresh(De));
      if (st.range(0) == 1) {
        P.setIdentity();
        factor.solveInPlace(P);
        benchmark::DoNotOptimize(P.data());
      }
    } else if (st.range(0) == 2) {
      pv = v;
      benchmark::DoNotOptimize(m.apply(pv));
    } else if (st.range(0) == 3) {
      pv.noalias() = 2.0 * (P * v);
      benchmark::DoNotOptimize(pv.data());
    } else {
      pv = v;
      factor.solveInPlace(pv);
      pv *= 2.0;
      benchmark::DoNotOptimize(pv.data());
    }
  }
  static const char* const kLabel[5] = {"refresh", "refresh, P formed (baseline)",
                                        "apply by the factor", "apply by P (baseline)",
                                        "apply by Eigen's solves (baseline)"};
  st.SetLabel(kLabel[st.range(0)]);
}
BENCHMARK(BM_CompositeMetric)->DenseRange(0, 4)->ArgName("route");

}  // namespace
}  // namespace apfc

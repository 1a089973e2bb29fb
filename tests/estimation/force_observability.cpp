// Numbers of docs/force-observability.md: the paper's estimator adapts psi_hat from
// Y3^T xb2 = W_lambda^T J K_f xb2, a function of the motion alone; the motion does not depend on
// the force channel (any torque along J^T), so that signal carries no information on lambda and
// vanishes as tracking converges. Prints a table (run with --gtest_also_run_disabled_tests not
// needed; `ctest -R estimation_force_observability -V` or the binary itself shows it).
#include <gtest/gtest.h>

#include <cstdio>

#include "paper_scenario.hpp"

using namespace apfc;
using namespace apfc::test;

namespace {

struct Variant {
  const char* name;
  ScenarioOptions opt;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  v.push_back({"paper (l1 = l2 = 1, y0 = 0)", ScenarioOptions{}});
  ScenarioOptions a;
  a.l2 = 0.7;
  a.lc2 = 0.35;
  a.amplitude = 0.6;  // q1d = sin t is out of reach for l2 = 0.7: |sin q1| <= 0.7 on the table
  v.push_back({"l2 = 0.7, lc2 = 0.35, q1d = 0.6 sin t", a});
  ScenarioOptions b;
  b.y0 = 0.1;
  v.push_back({"y0 = 0.1", b});
  return v;
}

// Over the second half: the learning signal J xb2, the largest psi_hat rate it can produce
// (|Gamma3^-1| |g| |K_f| |J xb2|, |g| <= sqrt(1 + T^2) for p = 2), the largest lambda_hat the
// Taylor restart every T allows (T times that rate), and the force error left.
struct Row {
  RunSummary s;
  double max_psi_rate = 0.0;
  double max_reachable_lambda_hat = 0.0;
};

Row measure(const Variant& v) {
  PaperScenario sc(v.opt);
  const PaperControllerParams cp = PaperScenario::paperParams();
  const SimulationResult res = sc.run(cp);
  Row row;
  row.s = sc.summarize(res);
  // psi_hat restarts from 0 every T: lambda_hat at t >= 10 s was built from t >= 10 s - T
  const double T = cp.taylor.T;
  const double g = std::sqrt(1.0 + T * T);
  const auto t = res.log.series("t"), jx = res.log.series("J_xb2_1");
  double max_j = 0.0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= row.s.t_half - T - 1e-9) max_j = std::max(max_j, std::abs(jx[i]));
  row.max_psi_rate = g * max_j / 10.0;  // |Gamma3^-1| = 0.1, K_f = 1
  row.max_reachable_lambda_hat = T * g * row.max_psi_rate;
  return row;
}

}  // namespace

TEST(ForceObservability, LearningSignalAgainstTheForceErrorItLeaves) {
  std::printf("\n%-40s %11s %11s %11s %11s %11s %11s\n", "scenario (paper law, t >= 10 s)",
              "max|Jxb2|", "rms|Jxb2|", "max|psidot|", "max|lamhat|", "mean(l-ld)", "max|l-ld|");
  for (const Variant& v : variants()) {
    const Row row = measure(v);
    ASSERT_TRUE(row.s.ok) << v.name << ": " << row.s.message;
    std::printf("%-40s %11.3e %11.3e %11.3e %11.3e %11.4f %11.4f\n", v.name, row.s.max_Jxb2,
                row.s.rms_Jxb2, row.max_psi_rate, row.s.max_lambda_hat, row.s.mean_force_error,
                row.s.max_force_error);
    // lambda_hat stays below what the signal could build within one Taylor interval
    EXPECT_LE(row.s.max_lambda_hat, row.max_reachable_lambda_hat + 1e-15) << v.name;
    // the force error is the paper law's (1 + K_f) lambda_d - lambda_d = 6 N, untouched
    EXPECT_NEAR(row.s.mean_force_error, 6.0, 0.5) << v.name;
    if (v.opt.l2 == 1.0 && v.opt.y0 == 0.0) {
      // the elbow branch of l1 = l2 on y0 = 0 is the line q2 = -2 q1: J xb2 = 0 up to rounding
      EXPECT_LT(row.s.max_Jxb2, 1e-11);
      EXPECT_LT(row.s.max_lambda_hat, 1e-12);
    } else {
      // curved manifold: J xb2 is not zero, yet 6-7 orders below what would correct the error
      EXPECT_GT(row.s.max_Jxb2, 1e-9) << v.name;
      EXPECT_LT(row.s.max_lambda_hat, 1e-5 * row.s.mean_force_error) << v.name;
    }
  }
}

TEST(ForceObservability, MotionIsBlindToTheForceChannel) {
  // two runs that differ only in lambda_d (6 N and 0 N): with scalar K_f every force term of
  // eq. 30, (I + K_f) J^T lambda_d and -K_f J^T lambda_hat, lies in range(J^T), which the
  // constraint absorbs; the motions (hence xb2, J xb2 and psi_hat) are the same to rounding and
  // lambda differs by (1 + K_f) 6 N. A non-scalar K_f = diag(1, 2) puts part of (I + K_f) J^T
  // lambda_d in the tangent space: then the motion does see the force command (not lambda).
  // eps_min = 0.1 keeps the law smooth; with the paper's eps -> 0 the switching du amplifies the
  // rounding differences of the two runs (printed for eps_min = 0 too, not asserted).
  std::printf("\n%-40s %-14s %-8s %13s %13s\n", "scenario (paper law)", "K_f", "eps_min", "max|dq|",
              "mean d(lambda)");
  for (const Variant& v : variants()) {
    for (int kf = 0; kf < 3; ++kf) {
      PaperControllerParams cp = PaperScenario::paperParams();
      if (kf == 1) cp.K_f = Eigen::Vector2d(1.0, 2.0).asDiagonal();
      cp.eps_min = kf == 2 ? 0.0 : 0.1;
      ScenarioOptions o6 = v.opt, o0 = v.opt;
      o0.lambda_d = 0.0;
      PaperScenario s6(o6), s0(o0);
      const SimulationResult r6 = s6.run(cp), r0 = s0.run(cp);
      ASSERT_TRUE(r6.ok() && r0.ok()) << v.name;
      double dq = 0.0, dlam = 0.0;
      for (const char* c : {"q_1", "q_2"}) {
        const auto a = r6.log.series(c), b = r0.log.series(c);
        for (size_t i = 0; i < a.size(); ++i) dq = std::max(dq, std::abs(a[i] - b[i]));
      }
      const auto la = r6.log.series("lambda_1"), lb = r0.log.series("lambda_1");
      for (size_t i = 0; i < la.size(); ++i) dlam += (la[i] - lb[i]) / la.size();
      std::printf("%-40s %-14s %-8.1f %13.3e %13.6f\n", v.name, kf == 1 ? "diag(1, 2)" : "1",
                  cp.eps_min, dq, dlam);
      if (kf == 0) {
        EXPECT_LT(dq, 1e-10) << v.name;
        EXPECT_NEAR(dlam, 12.0, 1e-6) << v.name;
      } else if (kf == 1) {
        EXPECT_GT(dq, 1e-6) << v.name;
      }
    }
  }
}

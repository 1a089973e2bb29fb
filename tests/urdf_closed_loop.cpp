// The paper's controller on URDF arms (issue: any serial arm): the redundant planar 3R and the
// 7-DoF iiwa14 with gravity and 20% parameter error, in continuous and sampled (1 kHz) modes.
// Bounds are the ones measured (docs/urdf-arms.md), with margin; each could fail.
#include <gtest/gtest.h>

#include "apfc/scenario/run.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

struct Window {
  double early = 0, late = 0;
};

// max_i |q_i - q_d,i| over [a0, a1) and [b0, b1)
Window positionError(const TrajectoryLog& log, int n, double a0, double a1, double b0, double b1) {
  Window w;
  for (long k = 0; k < log.numRows(); ++k) {
    const double t = log.at(k, 0);
    for (int i = 1; i <= n; ++i) {
      const double e = std::abs(log.at(k, log.column("q_" + std::to_string(i))) -
                                log.at(k, log.column("qd_" + std::to_string(i))));
      if (t >= a0 && t < a1) w.early = std::max(w.early, e);
      if (t >= b0 && t < b1) w.late = std::max(w.late, e);
    }
  }
  return w;
}

RunOutput run(const std::string& file, const std::string& mode, double duration) {
  auto sc =
      loadScenario(test::sourcePath(file),
                   {"simulation.mode=" + mode, "simulation.duration=" + std::to_string(duration)});
  return runScenario(*sc);
}

}  // namespace

TEST(UrdfClosedLoop, Planar3ConvergesAndHoldsTheTable) {
  for (const char* mode : {"continuous", "sampled"}) {
    const RunOutput r = run("scenarios/planar3_table.yaml", mode, 4.0);
    ASSERT_TRUE(r.result.ok()) << r.result.message;
    EXPECT_LT(r.metrics.max_phi, 1e-9) << mode;
    // starts at rest on the path (which starts at rest): the error is driven by the motion and
    // the 20% model error; within 4 s it is not yet decreasing (measured: 3.8e-4 rad over the
    // first 2 s, 4.6e-4 over [3, 4) s; 2.8e-4 over the last quarter of the 8 s scenario)
    const Window w = positionError(r.result.log, 3, 0.0, 2.0, 3.0, 4.0);
    EXPECT_LT(w.late, 1e-3) << mode;
    EXPECT_GT(w.early, 1e-5) << mode;  // the arm did move off the trajectory
    EXPECT_LT(r.metrics.max_force_err_second_half, 10.0) << mode;  // measured 6.1-8.4 N
  }
}

TEST(UrdfClosedLoop, Iiwa14TracksTheCircleWithGravityAndParameterError) {
  RunOutput c = run("scenarios/iiwa14_table.yaml", "continuous", 4.0);
  RunOutput s = run("scenarios/iiwa14_table.yaml", "sampled", 4.0);
  for (const RunOutput* r : {&c, &s}) {
    ASSERT_TRUE(r->result.ok()) << r->result.message;
    EXPECT_LT(r->metrics.max_phi, 1e-9);
    const Window w = positionError(r->result.log, 7, 0.5, 1.5, 3.0, 4.0);
    EXPECT_LT(w.late, 0.03);     // measured 1.4e-2 rad at 4 s, 1.1e-2 at 8 s
    EXPECT_LT(w.late, w.early);  // converging
    // the force is bounded but far from 10 N: the 20% gravity-model error presses into the table
    EXPECT_LT(r->metrics.max_force_err_second_half, 40.0);
    EXPECT_GT(r->metrics.mean_lambda_second_half, 10.0);
  }
  // sampled and continuous agree: same trajectory to 2e-3 rad
  double d = 0;
  for (long k = 0; k < c.result.log.numRows(); ++k)
    for (int i = 1; i <= 7; ++i) {
      const int col = c.result.log.column("q_" + std::to_string(i));
      d = std::max(d, std::abs(c.result.log.at(k, col) - s.result.log.at(k, col)));
    }
  EXPECT_LT(d, 2e-3);
}

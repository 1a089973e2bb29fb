// The constrained reference (the paper's q2 from eq. 61): its scalar Newton solve (one dependent
// coordinate) against the general solver it writes out, bit for bit, along a run's sample times
// and from poor seeds that need the step limit.
#include "apfc/trajectory/constrained_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "apfc/constraint/worktable.hpp"

using namespace apfc;

namespace {

// evaluates both routes at the times ts and expects the same bits of q, qd, qdd and status
void expectSameBits(const PlanarWorktable& c, std::vector<int> indep, std::vector<SineLaw> laws,
                    const Eigen::VectorXd& guess, const std::vector<double>& ts) {
  ConstrainedReference fast(c, indep, JointTrajectory(laws), guess);
  ConstrainedReference general(c, indep, JointTrajectory(laws), guess);
  general.setGenericSolve(true);
  Reference a(c.nq(), 1, 0), b(c.nq(), 1, 0);
  int checked = 0;
  for (double t : ts) {
    const Status sa = fast.evaluate(t, a), sb = general.evaluate(t, b);
    ASSERT_EQ(sa, sb) << "t = " << t;
    if (sa != Status::Ok) continue;
    ASSERT_TRUE(a.q == b.q && a.qd == b.qd && a.qdd == b.qdd)
        << "t = " << t << ": " << a.q.transpose() << " vs " << b.q.transpose();
    ++checked;
  }
  EXPECT_GT(checked, static_cast<int>(ts.size()) / 2);
}

}  // namespace

TEST(ConstrainedReference, ScalarNewtonGivesTheGeneralSolversBits) {
  // the paper's table and arm (q2 = -2 q1 on the elbow branch), at 1 kHz and at RK4's stages of
  // 0.1 ms over 3 s, and a three-link table with two independent joints
  std::vector<double> sampled, stages;
  for (int k = 0; k <= 3000; ++k) sampled.push_back(1e-3 * k);
  for (int k = 0; k <= 30000; ++k) stages.push_back(1e-4 * k + (k % 2 ? 5e-5 : 0.0));
  const PlanarWorktable paper({1.0, 1.0}, 0.0);
  Eigen::VectorXd g2(2);
  g2 << 0.0, -0.5;
  expectSameBits(paper, {0}, {SineLaw{1.0, 1.0}}, g2, sampled);
  expectSameBits(paper, {0}, {SineLaw{1.0, 1.0}}, g2, stages);
  const PlanarWorktable three({1.0, 0.8, 0.6}, -0.2);
  Eigen::VectorXd g3(3);
  g3 << 0.2, -0.6, 0.3;
  SineLaw l1{0.4, 1.3}, l2{0.3, 0.7};
  l2.offset = -0.6;
  expectSameBits(three, {0, 1}, {l1, l2}, g3, sampled);
}

TEST(ConstrainedReference, ScalarNewtonLimitsItsStepsAsTheGeneralSolver) {
  // widely spaced times: the extrapolated seed is far off, the 0.3 rad step limit acts
  const PlanarWorktable paper({1.0, 0.7}, 0.3);
  Eigen::VectorXd g(2);
  g << 0.5, -0.4;
  std::vector<double> ts;
  for (int k = 0; k <= 60; ++k) ts.push_back(0.37 * k);
  expectSameBits(paper, {0}, {SineLaw{0.6, 2.0}}, g, ts);
}

// Desired motion of redundant URDF arms from a task-space path: on the manifold exactly, and
// consistent in position, velocity and acceleration (finite differences).
#include <gtest/gtest.h>

#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace apfc;

namespace {

void checkConsistency(const std::string& file, double t_end) {
  auto sc = loadScenario(test::sourcePath(file), {"simulation.duration=" + std::to_string(t_end)});
  auto gen = sc->makeReference();
  const int n = sc->model->nq(), r = sc->constraint->dim();
  auto cd = sc->constraint->createData();
  Reference a(n, r, 3), b(n, r, 3), c(n, r, 3);
  Eigen::VectorXd phi(r), p(sc->constraint->sensorDim());
  const double h = 1e-4;  // central differences: error O(h^2 |q'''|) + O(1e-16 / h)
  double worst_v = 0, worst_a = 0, worst_phi = 0, worst_jqd = 0;
  for (double t = 0.05; t < t_end - 0.05; t += 0.0737) {
    ASSERT_EQ(gen->evaluate(t - h, a), Status::Ok);
    ASSERT_EQ(gen->evaluate(t + h, c), Status::Ok);
    ASSERT_EQ(gen->evaluate(t, b), Status::Ok);
    worst_v = std::max(worst_v, ((c.q - a.q) / (2 * h) - b.qd).cwiseAbs().maxCoeff());
    worst_a = std::max(worst_a, ((c.qd - a.qd) / (2 * h) - b.qdd).cwiseAbs().maxCoeff());
    sc->constraint->phi(b.q, *cd, phi);
    worst_phi = std::max(worst_phi, phi.cwiseAbs().maxCoeff());
    Eigen::MatrixXd J(r, n);
    sc->constraint->jacobian(b.q, *cd, J);
    worst_jqd = std::max(worst_jqd, (J * b.qd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_phi, 1e-11) << file;
  EXPECT_LT(worst_jqd, 1e-11) << file;
  // the spline is C2: velocity to O(h^2) ~ 1e-7; acceleration is piecewise linear in time, so
  // its central difference sees the jump of the third derivative at grid nodes: 1e-3 relative
  EXPECT_LT(worst_v, 1e-6) << file;
  EXPECT_LT(worst_a, 2e-2) << file;
}

}  // namespace

TEST(TaskSpaceReference, Planar3OnTheTableConsistent) {
  checkConsistency("scenarios/planar3_table.yaml", 2.0);
}
TEST(TaskSpaceReference, Iiwa14CircleConsistent) {
  checkConsistency("scenarios/iiwa14_table.yaml", 1.0);
}

TEST(TaskSpaceReference, ToolPointFollowsThePath) {
  auto sc =
      loadScenario(test::sourcePath("scenarios/iiwa14_table.yaml"), {"simulation.duration=1"});
  auto gen = sc->makeReference();
  auto cd = sc->constraint->createData();
  TaskPath path(sc->task_path);
  Reference ref(7, 1, 3);
  Eigen::VectorXd p(3), pd(3), pdd(3), pt(3);
  double worst = 0;
  for (double t = 0.0; t < 1.0; t += 0.01) {
    ASSERT_EQ(gen->evaluate(t, ref), Status::Ok);
    path.evaluate(t, p, pd, pdd);
    sc->tool_point(ref.q, *cd, pt);
    worst = std::max(worst, (pt - p).norm());
  }
  // spline interpolation between 1 ms IK nodes: O(h^4 |q''''|) ~ 1e-12 m
  EXPECT_LT(worst, 1e-9);
}

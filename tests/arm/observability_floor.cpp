// The observability floor (estimation/observability_floor.hpp) on the shipped tasks: the paper's
// two-link, whose whole parameter error the motion identifies (floor ~ 0), and the iiwa14 on the
// table, whose weight error at the tool is seen only through the circle's centripetal
// acceleration (docs/force-observability.md; achieved force error today 1.28 N).
#include "apfc/estimation/observability_floor.hpp"

#include <gtest/gtest.h>

#include "apfc/scenario/scenario.hpp"

namespace apfc {
namespace {

struct Loaded {
  std::unique_ptr<Scenario> s;
  std::vector<PathSample> path;
  double dt = 0.01;
};

Loaded load(const std::string& name) {
  Loaded L;
  L.s = loadScenario(std::string(APFC_SOURCE_DIR) + "/scenarios/" + name);
  auto ref = L.s->makeMotionReference();
  const int n = L.s->model->nq();
  Reference r(n, L.s->constraint->dim(), 0);
  for (double t = 0.0; t < L.s->sim.duration; t += L.dt) {
    EXPECT_EQ(ref->evaluate(t, r), Status::Ok);
    L.path.push_back({r.q, r.qd, r.qdd});
  }
  return L;
}

ObservabilityFloor floorOf(const Loaded& L) {
  return observabilityFloor(*L.s->model, *L.s->constraint, L.s->model->parameters(),
                            L.s->paper.theta_hat0, L.path, L.dt);
}

TEST(ObservabilityFloor, TwoLinkIdentifiesEverything) {
  const Loaded L = load("paper_2link_sensorless.yaml");
  const ObservabilityFloor f = floorOf(L);
  std::printf(
      "two-link: floor %.3g N (whole error %.3g N), %d of %d directions below the cutoff "
      "%.3g, sigma_min %.3g\n",
      f.floor, f.error_full, f.unidentified, static_cast<int>(f.singular_values.size()), f.cutoff,
      f.singular_values.minCoeff());
  EXPECT_EQ(f.unidentified, 0);
  EXPECT_LT(f.floor, 1e-9 * f.error_full + 1e-12);
  EXPECT_GT(f.error_full, 0.1);  // the whole error would move lambda by 0.17 N
}

TEST(ObservabilityFloor, IiwaOnTheTable) {
  const Loaded L = load("iiwa14_table_sensorless_hand.yaml");
  const ObservabilityFloor f = floorOf(L);
  std::printf(
      "iiwa14: floor %.3g N (whole error %.3g N; achieved today 1.28 N), %d of %d "
      "directions below the cutoff %.3g (sigma_tau %.3g N m, delta %.3g), sigma_max %.3g, "
      "sigma_min %.3g\n",
      f.floor, f.error_full, f.unidentified, static_cast<int>(f.singular_values.size()), f.cutoff,
      f.sigma_tau, f.delta, f.singular_values(0), f.singular_values(f.singular_values.size() - 1));
  EXPECT_GT(f.unidentified, 0);
  EXPECT_GT(f.floor, 0.0);
  EXPECT_LE(f.floor, f.error_full);
  // a noisier encoder raises the cutoff and the floor (monotone in the noise)
  ObservabilityFloorOptions noisy;
  noisy.encoder_noise = 1e-5;
  const ObservabilityFloor g =
      observabilityFloor(*L.s->model, *L.s->constraint, L.s->model->parameters(),
                         L.s->paper.theta_hat0, L.path, L.dt, noisy);
  std::printf("iiwa14, encoder noise 1e-5 rad: floor %.3g N, %d directions below %.3g\n", g.floor,
              g.unidentified, g.cutoff);
  EXPECT_GE(g.unidentified, f.unidentified);
}

}  // namespace
}  // namespace apfc

// The random-arm suite's references (docs/tuning-history.md, "Eleventh round: the three runs that
// never passed"): on a few arms the circle passes near a posture where the joint-space reference's
// accelerations burst (about 50 ms a lap), and there the model's torque error, not the gains,
// sets the force error (arm 37 without gravity misses both criteria only in that window). The
// test measures the peak max_t |qdd_d(t)|_inf of every arm's reference over one 4 s lap, sampled
// every 2 ms, and asserts the measured order: arms 28 and 37 are the two largest peaks of the
// fifty (52 and 31 rad/s^2 against a median of about 1 rad/s^2). Cost: about 35 s of CPU, the
// fifty scenarios' loading (the gains' design off, a 4 s reference).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "apfc/scenario/scenario.hpp"
#include "suite_file.hpp"

namespace apfc {
namespace {

double peakAcceleration(int seed) {
  const auto sc = loadScenario(suiteFile(static_cast<std::uint64_t>(seed), "apfc_reference_burst"),
                               {"robot.parameterization=full", "controller.tuning=off",
                                "simulation.duration=4", "report.t_transient=1"});
  auto ref = sc->makeMotionReference();
  Reference r(sc->model->nq(), sc->constraint->dim(), 0);
  double peak = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    EXPECT_EQ(ref->evaluate(0.002 * k, r), Status::Ok);
    peak = std::max(peak, r.qdd.cwiseAbs().maxCoeff());
  }
  return peak;
}

TEST(ReferenceBurst, Arms28And37HaveTheLargestPeaks) {
  std::vector<std::pair<double, int>> peaks;
  for (int seed = 1; seed <= 50; ++seed) peaks.emplace_back(peakAcceleration(seed), seed);
  std::sort(peaks.rbegin(), peaks.rend());
  std::vector<double> sorted;
  for (const auto& p : peaks) sorted.push_back(p.first);
  const double median = 0.5 * (sorted[24] + sorted[25]);
  std::printf("reference peaks: arm %d %.3g, arm %d %.3g, arm %d %.3g rad/s^2; median %.3g\n",
              peaks[0].second, peaks[0].first, peaks[1].second, peaks[1].first, peaks[2].second,
              peaks[2].first, median);
  EXPECT_EQ(std::min(peaks[0].second, peaks[1].second), 28);
  EXPECT_EQ(std::max(peaks[0].second, peaks[1].second), 37);
  EXPECT_GT(peaks[1].first, 20.0 * median);
}

}  // namespace
}  // namespace apfc

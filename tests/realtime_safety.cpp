// The per-sample calls allocate nothing: a counting global operator new and Eigen's
// EIGEN_RUNTIME_NO_MALLOC guard a thousand controller updates, plant solves and reference
// evaluations after one warm-up call.
#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load()) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace apfc;

namespace {

// Counts heap allocations (global new and Eigen) made by f.
template <typename F>
long allocationsOf(F&& f) {
  g_allocations = 0;
  g_counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  g_counting = false;
  return g_allocations.load();
}

}  // namespace

TEST(RealtimeSafety, CountingAllocatorSeesAllocations) {
  // the guard itself works: a std::vector allocation is counted
  const long n = allocationsOf([] {
    std::vector<int> v(100);
    v[0] = 1;
  });
  EXPECT_GE(n, 1);
}

TEST(RealtimeSafety, SampledPaperControllerUpdateDoesNotAllocate) {
  // the two-link (fixed-size path) and the iiwa (the dynamic-size parts, regressor-free route)
  for (const char* file : {"scenarios/paper_2link.yaml", "scenarios/iiwa14_table.yaml"}) {
    auto sc = loadScenario(test::sourcePath(file));
    auto controller = sc->makeController();
    auto reference = sc->makeReference();
    auto dyn = sc->makeDynamics();
    SampledController sampled(*controller, 1e-3);
    sampled.reset(0.0);
    Reference ref = sc->ref_template;
    const int n = sc->model->nq(), r = sc->constraint->dim();
    Eigen::VectorXd q = sc->q0, qd = sc->qd0, tau(n), qdd(n), lambda(r);
    // warm-up
    ASSERT_EQ(reference->evaluate(0.0, ref), Status::Ok);
    ASSERT_EQ(sampled.update(0.0, q, qd, ref, tau), Status::Ok);
    ASSERT_EQ(dyn->solve(0.0, q, qd, tau, qdd, lambda), Status::Ok);
    Status worst = Status::Ok;
    const long allocs = allocationsOf([&] {
      // 1000 samples across two Taylor interval boundaries, with a crude plant update
      for (int k = 1; k <= 1000; ++k) {
        const double t = 1e-3 * k;
        Status s = reference->evaluate(t, ref);
        if (s == Status::Ok) s = sampled.update(t, q, qd, ref, tau);
        if (s == Status::Ok) s = dyn->solve(t, q, qd, tau, qdd, lambda);
        if (s != Status::Ok) worst = s;
        qd += 1e-3 * qdd;
        q += 1e-3 * qd;
      }
    });
    EXPECT_EQ(worst, Status::Ok);
    EXPECT_EQ(allocs, 0) << file;
  }
}

TEST(RealtimeSafety, GuardedSampledUpdateWithFaultsDoesNotAllocate) {
  // torque limits, safe-torque damping and the watchdog in use; faults injected in the loop:
  // NaN and Inf readings, a saturating limit, a clock that jumps and one that stalls
  auto sc = loadScenario(test::sourcePath("scenarios/paper_2link.yaml"));
  auto controller = sc->makeController();
  auto reference = sc->makeReference();
  SampledController sampled(*controller, 1e-3);
  SampleGuardOptions guard;
  guard.torque_limit = Eigen::VectorXd::Constant(2, 5.0);
  guard.fault_damping = Eigen::VectorXd::Constant(2, 2.0);
  sampled.setGuard(guard);
  sampled.reset(0.0);
  Reference ref = sc->ref_template;
  Eigen::VectorXd q = sc->q0, qd = sc->qd0, q_bad = q, tau(2);
  ASSERT_EQ(reference->evaluate(0.0, ref), Status::Ok);
  ASSERT_EQ(sampled.update(0.0, q, qd, ref, tau), Status::Ok);
  long faults = 0, nonfinite_tau = 0;
  double t = 0.0;
  const long allocs = allocationsOf([&] {
    for (int k = 1; k <= 1000; ++k) {
      t += (k % 97 == 0) ? 7e-3 : (k % 89 == 0 ? 0.0 : 1e-3);
      (void)reference->evaluate(t, ref);
      q_bad = q;
      if (k % 13 == 0) q_bad[0] = std::numeric_limits<double>::quiet_NaN();
      if (k % 17 == 0) q_bad[1] = std::numeric_limits<double>::infinity();
      if (sampled.update(t, q_bad, qd, ref, tau) != Status::Ok) ++faults;
      if (!tau.allFinite()) ++nonfinite_tau;
    }
  });
  EXPECT_EQ(allocs, 0);
  EXPECT_GT(faults, 100);
  EXPECT_EQ(nonfinite_tau, 0);
  EXPECT_GT(sampled.counters().late_samples, 10);
  EXPECT_GT(sampled.counters().saturated_samples + sampled.counters().nonfinite_measurements, 0);
}

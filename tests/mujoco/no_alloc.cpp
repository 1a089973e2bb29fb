// After one warm-up call, MujocoPlant::advance and MujocoPlant::multipliers allocate nothing: not
// in apfc, and not in MuJoCo either (malloc and friends are interposed for the whole process, so
// calls from libmujoco count too). Its own binary: it replaces the C allocation functions.
// Skipped under AddressSanitizer, which owns malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "mujoco_test_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define APFC_COUNT_MALLOC 0
#else
#define APFC_COUNT_MALLOC 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

#if APFC_COUNT_MALLOC
namespace {
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

// glibc's own entry points, under the names it exports for this purpose
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace apfc::mujoco_test {
namespace {

long allocationsInLoop(Plant& plant, int steps) {
  const Vector q0 = Eigen::Vector2d(0.1, -0.2), qd0 = Vector::Zero(2);
  EXPECT_EQ(plant.reset(0.0, q0, qd0), Status::Ok);
  Vector tau(2), lambda(1);
  tau << 12.0, 6.0;  // presses the tool into the table (J^T 6 at q0, roughly)
  // warm-up
  EXPECT_EQ(plant.multipliers(tau, lambda), Status::Ok);
  EXPECT_EQ(plant.advance(1e-3, tau), Status::Ok);
  g_allocations = 0;
  g_counting = true;
  double sink = 0.0;
  for (int k = 0; k < steps; ++k) {
    tau[1] = 6.0 + 0.1 * static_cast<double>(k % 10);
    if (plant.multipliers(tau, lambda) != Status::Ok) break;
    if (plant.advance(1e-3, tau) != Status::Ok) break;
    sink += plant.q()[0] + plant.qd()[1] + plant.constraintResidual();
  }
  g_counting = false;
  EXPECT_TRUE(std::isfinite(sink));
  return g_allocations.load();
}

TEST(MujocoNoAlloc, AdvanceAndMultipliersAfterWarmUp) {
  if (!APFC_COUNT_MALLOC) GTEST_SKIP() << "AddressSanitizer owns malloc";
  // the counter works: an allocation in the window is seen
  g_allocations = 0;
  g_counting = true;
  Vector* v = new Vector(100);
  g_counting = false;
  delete v;
  ASSERT_GE(g_allocations.load(), 1);

  auto sc = paperScenario();
  for (bool bilateral : {false, true}) {
    MujocoPlant plant(twoLinkOptions(bilateral), sc->constraint.get());
    EXPECT_EQ(allocationsInLoop(plant, 300), 0) << (bilateral ? "bilateral" : "unilateral");
  }
  MujocoPlantOptions o = twoLinkOptions(false);
  o.integrator = MujocoPlantOptions::Integrator::Rk4;
  MujocoPlant plant(o, sc->constraint.get());
  EXPECT_EQ(allocationsInLoop(plant, 300), 0) << "rk4";
}

TEST(MujocoNoAlloc, BilateralResetPlacesTheFollowerWithoutAllocating) {
  if (!APFC_COUNT_MALLOC) GTEST_SKIP() << "AddressSanitizer owns malloc";
  // reset() solves the follower's normal equations (Gauss-Newton): in the workspace sized at
  // construction, not in a fresh MatrixXd
  auto sc = paperScenario();
  MujocoPlant plant(twoLinkOptions(true), sc->constraint.get());
  const Vector q0 = Eigen::Vector2d(0.1, -0.2), qd0 = Eigen::Vector2d(0.3, -0.1);
  ASSERT_EQ(plant.reset(0.0, q0, qd0), Status::Ok) << plant.lastError();
  g_allocations = 0;
  g_counting = true;
  const Status s = plant.reset(0.0, q0, qd0);
  g_counting = false;
  EXPECT_EQ(s, Status::Ok) << plant.lastError();
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace apfc::mujoco_test

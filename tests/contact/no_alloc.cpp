// TaskPhases::update allocates nothing over a whole contact task on MuJoCo (every phase, both
// switches of law, the detector's calibration): the C allocation functions are interposed for the
// whole process, so Eigen's and std's allocations count. Its own binary. Skipped under
// AddressSanitizer, which owns malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "task_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define APFC_CONTACT_COUNT_MALLOC 0
#else
#define APFC_CONTACT_COUNT_MALLOC 1
#endif

namespace {
std::atomic<bool> g_on{false};
std::atomic<long> g_calls{0};
}  // namespace

#if APFC_CONTACT_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

static void noteCall() {
  if (g_on.load(std::memory_order_relaxed)) g_calls.fetch_add(1);
}
void* malloc(std::size_t size) {
  noteCall();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  noteCall();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  noteCall();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  noteCall();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  noteCall();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;
}
}
#endif

namespace apfc::contact_test {
namespace {

TEST(ContactTaskNoAlloc, UpdateAllocatesNothingOverTheTask) {
#if !APFC_CONTACT_COUNT_MALLOC
  GTEST_SKIP() << "AddressSanitizer owns malloc";
#endif
  TaskOptions o;
  o.identify = true;  // the least squares' accumulation and its solve at the excitation's end too
  long updates = 0;
  o.around_update = [&](bool on) {
    updates += on ? 1 : 0;
    g_on.store(on);
  };
  const TaskRun r = runTwoLinkTask(o);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_TRUE(r.done);
  EXPECT_GT(updates, 20000);
  EXPECT_EQ(g_calls.load(), 0) << "allocations inside TaskPhases::update";
}

}  // namespace
}  // namespace apfc::contact_test

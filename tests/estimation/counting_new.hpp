// The allocation counters of the real-time tests: a counting global operator new (active while
// g_counting is set) and the recorder of Eigen's EIGEN_RUNTIME_NO_MALLOC failures
// (eigen_guard.hpp).
// Defines the replacement operators: include it in exactly one file of a test executable.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

namespace {
std::atomic<long> g_news{0};
std::atomic<bool> g_counting{false};
std::atomic<long> g_eigen_failures{0};
std::string g_first_eigen_failure;  // written only outside the guarded loops' hot path
}  // namespace

// out of line: inlined into a new/delete pair, GCC would flag free() of an operator-new pointer
// (-Wmismatched-new-delete), although this pair is consistent
#define APFC_TEST_OUT_OF_LINE __attribute__((noinline))

APFC_TEST_OUT_OF_LINE void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
APFC_TEST_OUT_OF_LINE void* operator new[](std::size_t n) { return operator new(n); }
APFC_TEST_OUT_OF_LINE void operator delete(void* p) noexcept { std::free(p); }
APFC_TEST_OUT_OF_LINE void operator delete[](void* p) noexcept { std::free(p); }
APFC_TEST_OUT_OF_LINE void operator delete(void* p, std::size_t) noexcept { std::free(p); }
APFC_TEST_OUT_OF_LINE void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace apfc_test {
void eigenAssertFailed(const char* condition, const char* file, int line) noexcept {
  if (g_eigen_failures.fetch_add(1) == 0) {
    // the first failure only; may allocate, but the loop is failing anyway
    const bool was = g_counting.exchange(false);
    g_first_eigen_failure = std::string(condition) + " at " + file + ":" + std::to_string(line);
    g_counting.store(was);
  }
}
}  // namespace apfc_test

// Force-included (-include) before every file of the real-time test's copy of the core: an
// eigen_assert that is active in every build type and records failures instead of aborting, so
// EIGEN_RUNTIME_NO_MALLOC reports a heap allocation inside Eigen as a counted test failure.
#pragma once

namespace apfc_test {
// Defined in realtime.cpp: counts the failure and keeps the first message.
void eigenAssertFailed(const char* condition, const char* file, int line) noexcept;
}  // namespace apfc_test

#define eigen_assert(x)                                                                \
  do {                                                                                 \
    if (!static_cast<bool>(x)) ::apfc_test::eigenAssertFailed(#x, __FILE__, __LINE__); \
  } while (false)

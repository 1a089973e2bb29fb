# Real-time safety of the baseline controllers and the force sensor (docs/baselines.md). Added by
# tests/CMakeLists.txt after tests/estimation, whose copy of the core built with
# EIGEN_RUNTIME_NO_MALLOC and the recording eigen_assert (apfc_estimation_nomalloc) it links.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(baselines_realtime realtime.cpp)
target_include_directories(baselines_realtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../estimation)
target_link_libraries(baselines_realtime PRIVATE apfc_estimation_nomalloc GTest::gtest
  GTest::gtest_main)
gtest_discover_tests(baselines_realtime DISCOVERY_TIMEOUT 60)

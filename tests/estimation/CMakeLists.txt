# Multiplier estimators, composite adaptation and the sensorless configuration (docs/sensorless.md,
# docs/force-observability.md). Added by tests/CMakeLists.txt with add_subdirectory(estimation).
find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per concept, named estimation_<base name of the test file>
set(apfc_estimation_tests
  model_multiplier
  momentum_observer
  adaptation
  projected_regressors
  paper_default
  sensorless
  force_observability
  law_theorem)
foreach(name ${apfc_estimation_tests})
  add_executable(estimation_${name} ${name}.cpp)
  target_link_libraries(estimation_${name} PRIVATE apfc::apfc GTest::gtest GTest::gtest_main)
  gtest_discover_tests(estimation_${name} DISCOVERY_TIMEOUT 60)
endforeach()

# the iiwa sensorless scenario, through the scenario loader
add_executable(estimation_iiwa_sensorless iiwa_sensorless.cpp)
target_link_libraries(estimation_iiwa_sensorless PRIVATE apfc_scenario GTest::gtest
  GTest::gtest_main)
target_compile_definitions(estimation_iiwa_sensorless PRIVATE
  APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(estimation_iiwa_sensorless DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Real-time safety. Eigen allocates with malloc, which a counting operator new does not see, and
# its EIGEN_RUNTIME_NO_MALLOC guard is an eigen_assert, compiled out in Release. So the test links
# its own copy of the core, built with EIGEN_RUNTIME_NO_MALLOC and an eigen_assert that records a
# failure instead of aborting (eigen_guard.hpp, force-included), active in every build type.
get_target_property(apfc_estimation_core_sources apfc SOURCES)
add_library(apfc_estimation_nomalloc STATIC EXCLUDE_FROM_ALL ${apfc_estimation_core_sources})
target_include_directories(apfc_estimation_nomalloc PUBLIC
  $<TARGET_PROPERTY:apfc,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(apfc_estimation_nomalloc PUBLIC Eigen3::Eigen Boost::headers)
target_compile_definitions(apfc_estimation_nomalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(apfc_estimation_nomalloc PUBLIC
  -include ${CMAKE_CURRENT_SOURCE_DIR}/eigen_guard.hpp)

add_executable(estimation_realtime realtime.cpp)
target_link_libraries(estimation_realtime PRIVATE apfc_estimation_nomalloc GTest::gtest
  GTest::gtest_main)
gtest_discover_tests(estimation_realtime DISCOVERY_TIMEOUT 60)

# The property suite of the composed controller (law_properties.cpp): every multiplier source x
# parameter law x model in closed loop under the same guards, so it links the guarded core too;
# the URDF loader is compiled into it (apfc_urdf links the unguarded core).
if(TARGET apfc_urdf)
  find_package(urdfdom REQUIRED CONFIG)
  add_executable(estimation_law_properties law_properties.cpp
    ${PROJECT_SOURCE_DIR}/src/urdf/urdf_loader.cpp)
  target_link_libraries(estimation_law_properties PRIVATE apfc_estimation_nomalloc
    urdfdom::urdfdom_model GTest::gtest GTest::gtest_main)
  target_compile_definitions(estimation_law_properties PRIVATE
    APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(estimation_law_properties DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

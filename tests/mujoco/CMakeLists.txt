# Tests of the MuJoCo plant (apfc_mujoco): the models against the analytic two-link and the URDF,
# the plant's contract, the paper controller in the loop, bilateral vs analytic agreement, the
# encoder model, and no allocation after warm-up (its own binary: it interposes malloc).
if(NOT TARGET apfc_mujoco)
  message(STATUS "apfc mujoco tests: skipped (no apfc_mujoco target)")
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

function(apfc_mujoco_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE apfc_mujoco apfc_scenario GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    APFC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endfunction()

apfc_mujoco_test(test_mujoco
  two_link_model.cpp
  mujoco_plant.cpp
  closed_loop.cpp
  bilateral.cpp
  iiwa.cpp
  joint_dynamics.cpp)
apfc_mujoco_test(test_mujoco_no_alloc no_alloc.cpp)

# the MuJoCo scenarios end to end (scenario files, runScenario, the command-line tool)
apfc_mujoco_test(test_mujoco_scenarios scenarios.cpp)
if(TARGET apfc_cli)
  target_compile_definitions(test_mujoco_scenarios PRIVATE APFC_CLI="$<TARGET_FILE:apfc_cli>")
  add_dependencies(test_mujoco_scenarios apfc_cli)
endif()

# Tests of the contact-task building blocks (issue 12): the free-space law, the momentum observer
# and contact detector, the excitation design, the payload shift, the phase machine (unit tests on
# the analytic model) and the whole task on MuJoCo (approach, detect, ramp, press, release).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_contact_blocks blocks.cpp free_identification.cpp)
target_link_libraries(test_contact_blocks PRIVATE apfc_scenario GTest::gtest GTest::gtest_main)
target_compile_definitions(test_contact_blocks PRIVATE APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_contact_blocks DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

if(TARGET apfc_mujoco)
  add_executable(test_contact_mujoco mujoco_task.cpp iiwa_task.cpp task_guard.cpp task_support.cpp)
  target_link_libraries(test_contact_mujoco PRIVATE apfc_mujoco apfc_scenario GTest::gtest
                        GTest::gtest_main)
  target_compile_definitions(test_contact_mujoco PRIVATE
    APFC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models" APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_contact_mujoco DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # the task from the scenario files (phases:, payload:) through the loader and runScenario
  add_executable(test_contact_scenarios phase_scenarios.cpp)
  target_link_libraries(test_contact_scenarios PRIVATE apfc_scenario GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_contact_scenarios PRIVATE APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_contact_scenarios DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # its own binary: it interposes malloc for the whole process
  add_executable(test_contact_no_alloc no_alloc.cpp task_support.cpp)
  target_link_libraries(test_contact_no_alloc PRIVATE apfc_mujoco apfc_scenario GTest::gtest
                        GTest::gtest_main)
  target_compile_definitions(test_contact_no_alloc PRIVATE
    APFC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models" APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_contact_no_alloc DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# Tests of the building blocks for arms nobody tuned (issue 11): joint friction and armature as
# parameters, pseudo-inertias and the natural adaptation law, gains designed from the model, the
# random-chain generator and the observability floor.
if(NOT TARGET apfc_urdf)
  message(STATUS "apfc arm tests: skipped (they load URDF models and need apfc_urdf)")
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)
get_filename_component(apfc_arm_models_dir "${CMAKE_CURRENT_SOURCE_DIR}/../../models" ABSOLUTE)

add_executable(test_arm
  pseudo_inertia.cpp
  natural_adaptation.cpp
  natural_adaptation_law.cpp
  pseudo_inertia_step.cpp
  pseudo_inertia_retraction.cpp
  tuning_auto.cpp
  joint_friction_model.cpp
  random_chain.cpp
  tuning.cpp
  observability_floor.cpp
  floor_excursion.cpp
  reference_burst.cpp
  sampled_prediction.cpp
  decimated_filter.cpp
  composite_metric.cpp
  prediction_normalisation.cpp
  composite_gate.cpp
  lower_cholesky.cpp
  lower_rank_update.cpp
  finite_sum.cpp
  ${PROJECT_SOURCE_DIR}/apps/apfc/tune_command.cpp)
target_include_directories(test_arm PRIVATE ${PROJECT_SOURCE_DIR}/apps/apfc)
target_link_libraries(test_arm PRIVATE apfc apfc_urdf apfc_scenario GTest::gtest_main)
target_compile_definitions(test_arm PRIVATE APFC_MODELS_DIR="${apfc_arm_models_dir}"
  APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_arm DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# real-time safety: links the EIGEN_RUNTIME_NO_MALLOC copy of the core of tests/estimation
if(TARGET apfc_estimation_nomalloc)
  add_executable(test_arm_realtime realtime.cpp)
  target_include_directories(test_arm_realtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../estimation)
  target_link_libraries(test_arm_realtime PRIVATE apfc_estimation_nomalloc GTest::gtest
    GTest::gtest_main)
  gtest_discover_tests(test_arm_realtime DISCOVERY_TIMEOUT 60)
endif()

# the closed loop on fifty random arms (random_arm_suite.cpp), in four ctest shards of the
# parameterised test so that ctest -j2 runs two at a time (about 90 s of CPU each)
add_executable(test_arm_suite random_arm_suite.cpp)
target_link_libraries(test_arm_suite PRIVATE apfc apfc_urdf apfc_scenario GTest::gtest_main)
foreach(shard RANGE 0 3)
  add_test(NAME arm_random_suite_${shard} COMMAND test_arm_suite)
  set_tests_properties(arm_random_suite_${shard} PROPERTIES TIMEOUT 900
    ENVIRONMENT "GTEST_TOTAL_SHARDS=4;GTEST_SHARD_INDEX=${shard}")
endforeach()

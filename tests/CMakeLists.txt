find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per test file: tests/<name>.cpp -> test_<name>
function(apfc_add_test name)
  add_executable(test_${name} ${name}.cpp ${ARGN})
  target_link_libraries(test_${name} PRIVATE apfc_scenario apfc_study GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    APFC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    APFC_CLI="$<$<TARGET_EXISTS:apfc_cli>:$<TARGET_FILE:apfc_cli>>")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB apfc_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${apfc_test_sources})
  get_filename_component(name ${src} NAME_WE)
  apfc_add_test(${name})
endforeach()

foreach(sub rbd estimation baselines mujoco report python contact arm reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# cmake --install + find_package(apfc) from another project
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 300)

# every scenario file runs end to end with `apfc run`, figures included (scenarios/*.yaml; the
# MuJoCo ones only in a build with the MuJoCo plant)
if(TARGET apfc_cli)
  file(GLOB apfc_scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
  foreach(file ${apfc_scenarios})
    get_filename_component(stem ${file} NAME_WE)
    if(stem MATCHES "mujoco" AND NOT TARGET apfc_mujoco)
      continue()
    endif()
    add_test(NAME scenario_${stem}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_scenario.sh $<TARGET_FILE:apfc_cli> ${file}
              ${CMAKE_CURRENT_BINARY_DIR}/scenario_runs/${stem})
    set_tests_properties(scenario_${stem} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

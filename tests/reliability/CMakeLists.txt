# Bad input, faults, output safety and installation (docs/reliability.md). Added by
# tests/CMakeLists.txt with add_subdirectory(reliability).
find_package(GTest REQUIRED)
include(GoogleTest)

foreach(name sample_guard streaming urdf_input)
  add_executable(reliability_${name} ${name}.cpp)
  target_include_directories(reliability_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(reliability_${name} PRIVATE apfc_scenario GTest::gtest GTest::gtest_main)
  target_compile_definitions(reliability_${name} PRIVATE APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(reliability_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

if(TARGET apfc_cli)
  # the command line against hostile input and output situations, one ctest per case
  foreach(case version model_nonfinite urdf_loop urdf_endless out_unwritable out_user_dirs
          failed_run_keeps_results tex_name figure_failure killed_run stale_partial progress
          saturation)
    add_test(NAME reliability_cli_${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh ${case} $<TARGET_FILE:apfc_cli>
              ${PROJECT_SOURCE_DIR})
    set_tests_properties(reliability_cli_${case} PROPERTIES TIMEOUT 300)
  endforeach()
  # installed and packaged: runs without the source tree
  add_test(NAME reliability_install_tree
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(reliability_install_tree PROPERTIES TIMEOUT 600)
  add_test(NAME reliability_deb_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(reliability_deb_package PROPERTIES TIMEOUT 600)
endif()

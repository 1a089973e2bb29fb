# libFuzzer targets (clang, -DAPFC_FUZZ=ON; docs/reliability.md): the URDF loader, the scenario
# loader with --set overrides and the `apfc model` arguments. Seed corpora: models/ and
# scenarios/ (fuzz/seeds.sh); fuzz/run.sh runs each target for a given time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "APFC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

function(apfc_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

if(TARGET apfc_urdf)
  apfc_add_fuzzer(fuzz_urdf fuzz_urdf.cpp)
  target_link_libraries(fuzz_urdf PRIVATE apfc_urdf)
endif()
apfc_add_fuzzer(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE apfc_scenario)
find_package(CLI11 REQUIRED)
apfc_add_fuzzer(fuzz_model_args fuzz_model_args.cpp ${PROJECT_SOURCE_DIR}/apps/apfc/model_command.cpp)
target_include_directories(fuzz_model_args PRIVATE ${PROJECT_SOURCE_DIR}/apps/apfc)
target_link_libraries(fuzz_model_args PRIVATE apfc_scenario CLI11::CLI11)

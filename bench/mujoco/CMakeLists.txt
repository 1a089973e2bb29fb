# Real-time factor of the MuJoCo plant with the paper controller in the loop, beside the analytic
# plant's. Run it with
#   bench_mujoco   (whole runs: five repetitions, medians; add --benchmark_filter=RealTime)
if(NOT TARGET apfc_mujoco)
  message(STATUS "bench_mujoco: skipped (no apfc_mujoco target)")
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(bench_mujoco bench_mujoco.cpp)
target_link_libraries(bench_mujoco PRIVATE apfc_mujoco apfc_scenario benchmark::benchmark)
target_compile_definitions(bench_mujoco PRIVATE
  APFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  APFC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# Rigid-body dynamics benchmarks: one binary, bench_rbd, apfc beside orocos-KDL on the iiwa14 and
# apfc on planar chains of n = 2..16. Run it with
#   bench_rbd --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
if(NOT TARGET apfc_urdf)
  message(STATUS "bench_rbd: skipped (it loads URDF models and needs apfc_urdf)")
  return()
endif()
find_package(benchmark REQUIRED)
get_filename_component(apfc_rbd_models_dir "${CMAKE_CURRENT_SOURCE_DIR}/../../models" ABSOLUTE)

add_executable(bench_rbd bench_rbd.cpp bench_filter_kernels.cpp)
target_link_libraries(bench_rbd PRIVATE apfc apfc_urdf benchmark::benchmark)
target_compile_definitions(bench_rbd PRIVATE APFC_MODELS_DIR="${apfc_rbd_models_dir}")

if(APFC_WITH_KDL)
  # kdl_parser found directly: its CMake config pulls in ROS's ament chain (see tests/rbd)
  find_package(orocos_kdl QUIET)
  find_path(APFC_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
  find_library(APFC_KDL_PARSER_LIBRARY kdl_parser)
  if(orocos_kdl_FOUND AND APFC_KDL_PARSER_INCLUDE_DIR AND APFC_KDL_PARSER_LIBRARY)
    target_compile_definitions(bench_rbd PRIVATE APFC_BENCH_WITH_KDL)
    target_include_directories(bench_rbd SYSTEM PRIVATE
      ${orocos_kdl_INCLUDE_DIRS} ${APFC_KDL_PARSER_INCLUDE_DIR})
    target_link_libraries(bench_rbd PRIVATE ${APFC_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES})
  else()
    message(STATUS "bench_rbd: orocos-KDL or kdl_parser not found, built without the KDL side")
  endif()
endif()

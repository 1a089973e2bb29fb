cmake_minimum_required(VERSION 3.22)
project(apfc VERSION 0.1.0 LANGUAGES CXX)

# Adaptive position/force control of constrained manipulators without a force sensor.

option(APFC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(APFC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(APFC_BUILD_APPS "Build the apfc command-line tool" ON)
option(APFC_WITH_URDF "Build the URDF loader (urdfdom)" ON)
option(APFC_WITH_MUJOCO "Build the MuJoCo plant (libmujoco-dev)" ON)
option(APFC_WITH_KDL "Build the orocos-KDL cross-checks and benchmarks" ON)
option(APFC_WITH_REPORT "Build `apfc report` (the HTML page; Node.js and npm at build time)" ON)
option(APFC_WITH_PYTHON "Build the Python package apfc (pybind11, python3-dev)" ON)
option(APFC_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(APFC_FUZZ "Build the libFuzzer targets in fuzz/ (clang; everything with ASan)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# no -march=native: Debian's prebuilt Eigen-based libraries (KDL) crash in Eigen's aligned free
add_compile_options(-Wall -Wextra -Wpedantic)
if(APFC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(APFC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

# ---- core library: Eigen and Boost.Odeint only
file(GLOB_RECURSE apfc_core_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/constraint/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/trajectory/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/estimation/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/control/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp)
add_library(apfc ${apfc_core_sources})
add_library(apfc::apfc ALIAS apfc)
target_include_directories(apfc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(apfc PUBLIC Eigen3::Eigen Boost::headers)
set_target_properties(apfc PROPERTIES EXPORT_NAME apfc)
set(apfc_export_targets apfc)

# ---- adapters, each in its own target
if(APFC_WITH_URDF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/urdf/CMakeLists.txt)
  add_subdirectory(src/urdf)
endif()
if(APFC_WITH_MUJOCO AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/mujoco/CMakeLists.txt)
  add_subdirectory(src/mujoco)
endif()
add_subdirectory(src/scenario)
add_subdirectory(src/study)
if(APFC_BUILD_APPS)
  add_subdirectory(apps/apfc)
endif()
if(APFC_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(APFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APFC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(APFC_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install and package config: find_package(apfc [COMPONENTS scenario urdf mujoco study
# python]) gives apfc::apfc (Eigen and the Boost headers only) and the components asked for, each
# an export set of its own with its own dependencies (cmake/apfcConfig.cmake.in)
install(DIRECTORY include/apfc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(apfc_components)
foreach(target IN LISTS apfc_export_targets)
  if(target STREQUAL "apfc")
    set(component core)
    set(set_name apfcTargets)
  else()
    string(REPLACE "apfc_" "" component ${target})
    list(APPEND apfc_components ${component})
    set(set_name apfc-${component}Targets)
  endif()
  install(TARGETS ${target} EXPORT ${set_name}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT ${set_name} NAMESPACE apfc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/apfc)
endforeach()
# the Python bindings (a target apfc_python, if built) are the component python
if(TARGET apfc_python)
  list(APPEND apfc_components python)
endif()
string(REPLACE ";" " " APFC_COMPONENTS "${apfc_components}")
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/apfcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/apfcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/apfc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/apfcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/apfcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/apfcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/apfc)

# scenarios and models, side by side as in the source tree (a scenario names its models by
# relative path, ../models/...): share/apfc/scenarios, share/apfc/models
install(DIRECTORY scenarios models DESTINATION ${CMAKE_INSTALL_DATADIR}/apfc)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/apfc)

# ---- Debian package: cpack -G DEB in the build directory
include(cmake/apfcPackaging.cmake)

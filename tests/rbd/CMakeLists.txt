# Rigid-body dynamics tests: properties over every model (test_rbd), the real-time no-allocation
# check (test_rbd_no_alloc) and cross-checks against orocos-KDL and MuJoCo on the same URDFs.
if(NOT TARGET apfc_urdf)
  message(STATUS "apfc rbd tests: skipped (they load URDF models and need apfc_urdf)")
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)
get_filename_component(apfc_rbd_models_dir "${CMAKE_CURRENT_SOURCE_DIR}/../../models" ABSOLUTE)

function(apfc_rbd_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE apfc apfc_urdf GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE APFC_MODELS_DIR="${apfc_rbd_models_dir}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

apfc_rbd_test(test_rbd
  chain.cpp
  kinematics.cpp
  kinematics_cache.cpp
  rnea.cpp
  crba.cpp
  coriolis.cpp
  regressor.cpp
  slotine_li_products.cpp
  momentum_regressor.cpp
  base_parameters.cpp
  chain_robot_model.cpp
  task_constraints.cpp
  urdf_loader.cpp)

# its own binary: it replaces the global allocation functions
apfc_rbd_test(test_rbd_no_alloc no_alloc.cpp)

if(APFC_WITH_KDL)
  # kdl_parser's own CMake config drags in ROS's urdf -> pluginlib -> ament_cmake chain, which
  # runs a Python helper and fails unless ament_package is importable by the first python3 on
  # PATH; the library itself needs nothing of that, so find its header and library directly.
  find_package(orocos_kdl QUIET)
  find_path(APFC_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
  find_library(APFC_KDL_PARSER_LIBRARY kdl_parser)
  if(orocos_kdl_FOUND AND APFC_KDL_PARSER_INCLUDE_DIR AND APFC_KDL_PARSER_LIBRARY)
    apfc_rbd_test(test_rbd_kdl kdl_crosscheck.cpp)
    target_include_directories(test_rbd_kdl SYSTEM PRIVATE
      ${orocos_kdl_INCLUDE_DIRS} ${APFC_KDL_PARSER_INCLUDE_DIR})
    target_link_libraries(test_rbd_kdl PRIVATE ${APFC_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES})
  else()
    message(STATUS "apfc rbd tests: orocos-KDL or kdl_parser not found, KDL cross-check skipped")
  endif()
endif()

if(APFC_WITH_MUJOCO)
  find_package(mujoco QUIET)
  if(mujoco_FOUND)
    apfc_rbd_test(test_rbd_mujoco mujoco_crosscheck.cpp)
    # Debian's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r/ (absent unless libqhull-dev is
    # installed) among the imported target's include directories, which CMake rejects. Then link
    # the library file and the existing directories instead (the imported target stays untouched,
    # it may belong to another directory).
    get_target_property(apfc_mujoco_dirs mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    set(apfc_mujoco_existing_dirs)
    set(apfc_mujoco_missing_dir FALSE)
    foreach(dir IN LISTS apfc_mujoco_dirs)
      if(EXISTS "${dir}")
        list(APPEND apfc_mujoco_existing_dirs "${dir}")
      else()
        set(apfc_mujoco_missing_dir TRUE)
      endif()
    endforeach()
    if(apfc_mujoco_missing_dir)
      get_target_property(apfc_mujoco_library mujoco::mujoco LOCATION)
      target_include_directories(test_rbd_mujoco SYSTEM PRIVATE ${apfc_mujoco_existing_dirs})
      target_link_libraries(test_rbd_mujoco PRIVATE ${apfc_mujoco_library})
    else()
      target_link_libraries(test_rbd_mujoco PRIVATE mujoco::mujoco)
    endif()
  else()
    message(STATUS "apfc rbd tests: MuJoCo not found, MuJoCo cross-check skipped")
  endif()
endif()

# The MuJoCo 2.2.2 plant (Debian's libmujoco-dev): an independent physics back-end for apfc::Plant.
find_package(mujoco REQUIRED)
# Debian's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r/ (absent unless libqhull-dev is
# installed) among the imported target's include directories, which CMake rejects: keep the
# existing ones.
get_target_property(apfc_mujoco_dirs mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(apfc_mujoco_existing_dirs)
foreach(dir IN LISTS apfc_mujoco_dirs)
  if(EXISTS "${dir}")
    list(APPEND apfc_mujoco_existing_dirs "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${apfc_mujoco_existing_dirs}")

add_library(apfc_mujoco
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_plant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_plant_options.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_plant_step.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/payload.cpp)
add_library(apfc::mujoco ALIAS apfc_mujoco)
set_target_properties(apfc_mujoco PROPERTIES EXPORT_NAME mujoco)
target_link_libraries(apfc_mujoco PUBLIC apfc mujoco::mujoco)
set(apfc_export_targets ${apfc_export_targets} apfc_mujoco PARENT_SCOPE)

# URDF adapter: apfc::urdf builds an apfc::rbd::Chain from a URDF file through urdfdom.
# urdfdom's config defines the imported targets urdfdom::urdfdom_model (and _world, _sensor,
# _model_state) plus urdfdom_INCLUDE_DIRS / urdfdom_LIBRARIES; only the model parser is needed.
find_package(urdfdom REQUIRED CONFIG)

add_library(apfc_urdf urdf_loader.cpp joint_dynamics.cpp)
add_library(apfc::urdf ALIAS apfc_urdf)
target_link_libraries(apfc_urdf PUBLIC apfc PRIVATE urdfdom::urdfdom_model)
set_target_properties(apfc_urdf PROPERTIES EXPORT_NAME urdf)

set(apfc_export_targets ${apfc_export_targets} apfc_urdf PARENT_SCOPE)

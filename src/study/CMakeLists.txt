# parameter studies and controller comparisons: cases of scenario overrides run on a thread pool,
# their summaries collected into tables
find_package(Threads REQUIRED)
file(GLOB apfc_study_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(apfc_study ${apfc_study_sources})
add_library(apfc::study ALIAS apfc_study)
set_target_properties(apfc_study PROPERTIES EXPORT_NAME study)
target_link_libraries(apfc_study PUBLIC apfc_scenario Threads::Threads)
set(apfc_export_targets ${apfc_export_targets} apfc_study PARENT_SCOPE)

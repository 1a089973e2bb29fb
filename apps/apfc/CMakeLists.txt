find_package(CLI11 REQUIRED)
add_executable(apfc_cli main.cpp figures.cpp model_command.cpp study_command.cpp tune_command.cpp)
set_target_properties(apfc_cli PROPERTIES OUTPUT_NAME apfc)
target_link_libraries(apfc_cli PRIVATE apfc_scenario apfc_study CLI11::CLI11)
# the figure script: in the source tree for the build, in share/apfc once installed
target_compile_definitions(apfc_cli PRIVATE
  APFC_FIGURES_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/figures.py"
  APFC_FIGURES_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/apfc/figures.py"
  APFC_SCRIPTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  APFC_SCRIPTS_INSTALLED_DIR="${CMAKE_INSTALL_FULL_DATADIR}/apfc"
  APFC_DEFAULT_SCENARIO_SOURCE="${PROJECT_SOURCE_DIR}/scenarios/paper_2link.yaml")
install(TARGETS apfc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES figures.py compare.py study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/apfc)

find_package(CLI11 REQUIRED)
add_executable(apfc_cli main.cpp data_dir.cpp figures.cpp model_command.cpp progress.cpp
                        result_dir.cpp run_command.cpp study_command.cpp)
set_target_properties(apfc_cli PROPERTIES OUTPUT_NAME apfc)
target_link_libraries(apfc_cli PRIVATE apfc_scenario apfc_study CLI11::CLI11)
# data (figure scripts, scenarios, models): share/apfc relative to the running binary once
# installed (wherever the prefix is), else this source tree
file(RELATIVE_PATH apfc_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/apfc)
target_compile_definitions(apfc_cli PRIVATE
  APFC_VERSION="${PROJECT_VERSION}"
  APFC_DATA_FROM_BIN="${apfc_data_from_bin}"
  APFC_SCRIPTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  APFC_PROJECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS apfc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(FILES figures.py compare.py study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/apfc
        COMPONENT cli)

find_package(CLI11 REQUIRED)
add_executable(apfc_cli main.cpp data_dir.cpp figures.cpp model_command.cpp progress.cpp
                        result_dir.cpp run_command.cpp study_command.cpp tune_command.cpp
                        report_command.cpp report_data.cpp report_anim.cpp report_series.cpp
                        report_page.cpp)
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
  APFC_MODELS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/models"
  APFC_PROJECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS apfc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(FILES figures.py phase_figures.py compare.py study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/apfc
        COMPONENT cli)

# `apfc report`: web/ bundled by esbuild (npm ci from the committed package-lock.json) into one
# script and one style sheet, embedded in the binary, so the page needs no source tree.
if(APFC_WITH_REPORT)
  find_program(APFC_NODE node)
  find_program(APFC_NPM npm)
  if(NOT APFC_NODE OR NOT APFC_NPM)
    message(FATAL_ERROR "APFC_WITH_REPORT: node and npm are needed to bundle the report page "
                        "(scripts/install-deps.sh installs Debian's nodejs and npm); or configure "
                        "with -DAPFC_WITH_REPORT=OFF to build apfc without `apfc report`")
  endif()
  enable_language(ASM)
  set(web ${PROJECT_SOURCE_DIR}/web)
  set(APFC_WEB_BUILD ${CMAKE_CURRENT_BINARY_DIR}/web CACHE INTERNAL "report bundle build dir")
  set(wb ${APFC_WEB_BUILD})
  set(APFC_REPORT_DIST ${wb}/dist)
  file(MAKE_DIRECTORY ${wb})
  add_custom_command(OUTPUT ${wb}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E copy ${web}/package.json ${web}/package-lock.json ${wb}
    COMMAND ${APFC_NPM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${wb}
    DEPENDS ${web}/package.json ${web}/package-lock.json
    COMMENT "npm ci (web/package-lock.json)")
  file(GLOB web_sources CONFIGURE_DEPENDS ${web}/src/*)
  add_custom_command(OUTPUT ${wb}/dist/report.js ${wb}/dist/report.css
    COMMAND ${CMAKE_COMMAND} -E copy ${web}/build.mjs ${wb}/build.mjs
    COMMAND ${APFC_NODE} ${wb}/build.mjs ${wb}/dist ${wb}/node_modules ${web}/src
    DEPENDS ${web}/build.mjs ${web_sources} ${wb}/node_modules/.package-lock.json
    COMMENT "esbuild: the report page's script and styles")
  add_custom_target(apfc_report_bundle DEPENDS ${wb}/dist/report.js ${wb}/dist/report.css)
  configure_file(report_assets.S.in ${CMAKE_CURRENT_BINARY_DIR}/report_assets.S @ONLY)
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/report_assets.S PROPERTIES
    OBJECT_DEPENDS "${wb}/dist/report.js;${wb}/dist/report.css")
  target_sources(apfc_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/report_assets.S)
  add_dependencies(apfc_cli apfc_report_bundle)
  target_compile_definitions(apfc_cli PRIVATE APFC_WITH_REPORT=1)
endif()

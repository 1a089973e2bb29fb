# The report page in a real browser: headless Chromium (Debian's chromium) driven by
# playwright-core from web/'s node_modules. Screenshots land in tests/report/out/ of the build.
if(NOT TARGET apfc_cli OR NOT APFC_WITH_REPORT)
  return()
endif()
find_program(APFC_CHROMIUM chromium PATHS /usr/bin)
if(NOT APFC_CHROMIUM)
  message(WARNING "chromium not found: the report browser tests are not registered")
  return()
endif()
foreach(stem paper_2link iiwa14_table_sensorless)
  add_test(NAME report_browser_${stem}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_report_test.sh $<TARGET_FILE:apfc_cli>
            ${PROJECT_SOURCE_DIR}/scenarios/${stem}.yaml ${CMAKE_CURRENT_BINARY_DIR}/out/${stem}
            ${APFC_NODE} ${APFC_WEB_BUILD}/node_modules)
  set_tests_properties(report_browser_${stem} PROPERTIES TIMEOUT 300)
endforeach()

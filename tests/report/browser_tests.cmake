# The report in headless Chromium (browser_tests.sh), one ctest test per report kind.
# Skipped (exit 77) when node or Chromium is missing; without the bundle (no node/npm at
# configure time) they are registered as skipped with the reason.
set(report_cases fly plan basin run large)
foreach(case ${report_cases})
  if(FLATFLIGHT_REPORT_BUNDLE AND TARGET flatflight_cli)
    add_test(NAME report_browser_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_tests.sh ${case}
              $<TARGET_FILE:flatflight_cli> ${FLATFLIGHT_REPORT_MODULES} ${PROJECT_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
  else()
    add_test(NAME report_browser_${case}
      COMMAND sh -c "echo 'skipped: built without the report bundle (needs node and npm: scripts/setup)'; exit 77")
  endif()
  set_tests_properties(report_browser_${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
    LABELS report)
endforeach()

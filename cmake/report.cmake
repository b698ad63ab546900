# The run report's front-end (apps/report): npm ci, then esbuild bundles the JavaScript and
# CSS into one HTML template, which embed.mjs turns into a C++ source of the library together
# with the figures script. npm ci reruns only when package-lock.json changes, the bundle only
# when a source of apps/report changes. Without node and npm the library still builds: the
# embedded texts are empty and `flatflight report` says how to get them.
find_program(FLATFLIGHT_NODE node)
find_program(FLATFLIGHT_NPM npm)
set(FLATFLIGHT_REPORT_DIR ${PROJECT_SOURCE_DIR}/apps/report)
set(FLATFLIGHT_REPORT_BUILD ${PROJECT_BINARY_DIR}/report)
set(FLATFLIGHT_REPORT_MODULES ${FLATFLIGHT_REPORT_BUILD}/node_modules)
set(report_embedded ${FLATFLIGHT_REPORT_BUILD}/report_embedded.cpp)
file(MAKE_DIRECTORY ${FLATFLIGHT_REPORT_BUILD})

if(FLATFLIGHT_NODE AND FLATFLIGHT_NPM)
  set(FLATFLIGHT_REPORT_BUNDLE ON)
  file(GLOB report_sources CONFIGURE_DEPENDS ${FLATFLIGHT_REPORT_DIR}/src/*)
  add_custom_command(
    OUTPUT ${FLATFLIGHT_REPORT_BUILD}/npm-ci.stamp
    COMMAND ${CMAKE_COMMAND} -E copy ${FLATFLIGHT_REPORT_DIR}/package.json
            ${FLATFLIGHT_REPORT_DIR}/package-lock.json ${FLATFLIGHT_REPORT_BUILD}/
    COMMAND ${FLATFLIGHT_NPM} ci --prefix ${FLATFLIGHT_REPORT_BUILD} --no-audit --no-fund
            --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${FLATFLIGHT_REPORT_BUILD}/npm-ci.stamp
    DEPENDS ${FLATFLIGHT_REPORT_DIR}/package.json ${FLATFLIGHT_REPORT_DIR}/package-lock.json
    COMMENT "report: npm ci (apps/report/package-lock.json)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${FLATFLIGHT_REPORT_BUILD}/report-template.html
    COMMAND ${FLATFLIGHT_NODE} ${FLATFLIGHT_REPORT_DIR}/build.mjs
            --modules ${FLATFLIGHT_REPORT_MODULES}
            --out ${FLATFLIGHT_REPORT_BUILD}/report-template.html
    DEPENDS ${FLATFLIGHT_REPORT_BUILD}/npm-ci.stamp ${FLATFLIGHT_REPORT_DIR}/build.mjs
            ${report_sources}
    COMMENT "report: bundling apps/report (esbuild)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${report_embedded}
    COMMAND ${FLATFLIGHT_NODE} ${FLATFLIGHT_REPORT_DIR}/embed.mjs ${report_embedded}
            ${FLATFLIGHT_REPORT_BUILD}/report-template.html ${FLATFLIGHT_REPORT_DIR}/figures.py
    DEPENDS ${FLATFLIGHT_REPORT_BUILD}/report-template.html ${FLATFLIGHT_REPORT_DIR}/embed.mjs
            ${FLATFLIGHT_REPORT_DIR}/figures.py
    COMMENT "report: embedding the bundle into the library"
    VERBATIM)
else()
  set(FLATFLIGHT_REPORT_BUNDLE OFF)
  message(STATUS "report: node/npm not found; flatflight report will say how to get the bundle")
  file(WRITE ${report_embedded}.in
    "// Built without node/npm: no report bundle (cmake/report.cmake).\n"
    "#include <string_view>\n"
    "namespace flatflight::io::detail {\n"
    "std::string_view report_template_text() { return {}; }\n"
    "std::string_view report_figures_text() { return {}; }\n"
    "}  // namespace flatflight::io::detail\n")
  configure_file(${report_embedded}.in ${report_embedded} COPYONLY)
endif()
target_sources(flatflight PRIVATE ${report_embedded})

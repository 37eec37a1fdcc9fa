# Browser tests of the dashboard (web/): headless Debian Chromium driven by playwright-core
# from web/node_modules, against the real `scole serve` on a free loopback port.
# They skip (exit 77) when web/node_modules or /usr/bin/chromium are missing.
# Screenshots land in ${CMAKE_BINARY_DIR}/test-artifacts.
find_program(NODE_EXECUTABLE node)
set(SCOLE_WEB_DIR ${SCOLE_SOURCE_DIR}/web)

if(NOT NODE_EXECUTABLE OR NOT TARGET scole)
  add_test(NAME browser_dashboard COMMAND sh -c "echo 'SKIP: node is not installed or there is no scole target'; exit 77")
  set_tests_properties(browser_dashboard PROPERTIES SKIP_RETURN_CODE 77 LABELS browser)
  return()
endif()

add_test(NAME browser_dashboard
  COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard.test.mjs $<TARGET_FILE:scole>
          --web ${SCOLE_WEB_DIR} --artifacts ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(browser_dashboard PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS browser RUN_SERIAL TRUE)

# The OpenAPI document as client generators read it: valid for @apidevtools/swagger-parser, and
# openapi-typescript generates a typed client from it (both from web/node_modules; 77 = skipped).
add_test(NAME openapi_document
  COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/openapi.test.mjs $<TARGET_FILE:scole> --web ${SCOLE_WEB_DIR})
set_tests_properties(openapi_document PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS browser)

# The dashboard's pure modules (paper comparison, CSV export, mode descriptions, maneuver series).
add_test(NAME web_unit COMMAND ${NODE_EXECUTABLE} --test ${SCOLE_WEB_DIR}/test/)
set_tests_properties(web_unit PROPERTIES TIMEOUT 60 LABELS browser)

# The figure gallery's pictures (docs/figures.md): each figure's named scenario as a job, the
# dashboard's view of it screenshot by element, each checked for data (traces, points, a drawn 3D
# view); into test-artifacts/figures/ (scripts/update-figures.sh copies them into docs/img/figures/).
add_test(NAME browser_figures
  COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/figures.mjs $<TARGET_FILE:scole>
          --web ${SCOLE_WEB_DIR} --out ${CMAKE_BINARY_DIR}/test-artifacts/figures --figures ${SCOLE_SOURCE_DIR}/docs/figures.md)
set_tests_properties(browser_figures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS browser RUN_SERIAL TRUE)

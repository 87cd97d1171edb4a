# The JavaScript client (client/js) against the built connect2d-server, with node's test runner.
# Needs Node 20 or newer; without it the test reports itself skipped. TypeScript (pinned in
# package-lock.json) goes into the build tree (js.install, a fixture) to check the declarations;
# without npm that check reports itself skipped.
find_program(CONNECT2D_NODE node)
set(CONNECT2D_JS_DEPS ${CMAKE_CURRENT_BINARY_DIR}/node)

if(CONNECT2D_NODE)
  add_test(NAME js.install
           COMMAND ${CONNECT2D_NODE} ${PROJECT_SOURCE_DIR}/tests/browser/install.cjs ${CONNECT2D_JS_DEPS}
                   ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME js.client COMMAND ${CONNECT2D_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/run.cjs)
else()
  set(skip "echo 'SKIP: node not found; the JavaScript client tests need Node 20 or newer'; exit 77")
  add_test(NAME js.install COMMAND sh -c "${skip}")
  add_test(NAME js.client COMMAND sh -c "${skip}")
endif()
set_tests_properties(js.install PROPERTIES
  LABELS js
  TIMEOUT 300
  SKIP_RETURN_CODE 77
  FIXTURES_SETUP connect2d_js_deps)
# The test runs the daemon binary, so building the default target (which includes it) comes first.
set_tests_properties(js.client PROPERTIES
  LABELS js
  TIMEOUT 180
  SKIP_RETURN_CODE 77
  FIXTURES_REQUIRED connect2d_js_deps
  ENVIRONMENT "CONNECT2D_SERVER_BINARY=$<TARGET_FILE:connect2d-server>;TSC=${CONNECT2D_JS_DEPS}/node_modules/.bin/tsc")

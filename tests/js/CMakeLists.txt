# The JavaScript client (client/js) against the built connect2d-server, with node's test runner.
# Needs Node 20 or newer; without it the test reports itself skipped.
find_program(CONNECT2D_NODE node)

if(CONNECT2D_NODE)
  add_test(NAME js.client COMMAND ${CONNECT2D_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/run.cjs)
else()
  add_test(NAME js.client COMMAND sh -c "echo 'SKIP: node not found; the JavaScript client tests need Node 20 or newer'; exit 77")
endif()
# The test runs the daemon binary, so building the default target (which includes it) comes first.
set_tests_properties(js.client PROPERTIES
  LABELS js
  TIMEOUT 180
  SKIP_RETURN_CODE 77
  ENVIRONMENT "CONNECT2D_SERVER_BINARY=$<TARGET_FILE:connect2d-server>")

# The page that connect2d-server serves at /, in Debian's Chromium (/usr/bin/chromium) driven by
# playwright-core. The npm packages go into the build tree (browser.install, a fixture), never the
# source tree; no browser is downloaded. Without node, npm or Chromium the tests report themselves
# skipped.
find_program(CONNECT2D_NODE node)
set(CONNECT2D_BROWSER_DEPS ${CMAKE_CURRENT_BINARY_DIR}/node)
set(CONNECT2D_BROWSER_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
# One test per file: page (what is drawn and said), access (keyboard, contrast, live region),
# phone (touch, 390 x 844), scale (timings at 50,000 points, printed).
set(CONNECT2D_BROWSER_TESTS page access phone scale)

if(CONNECT2D_NODE)
  add_test(NAME browser.install COMMAND ${CONNECT2D_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/install.cjs ${CONNECT2D_BROWSER_DEPS})
  foreach(name IN LISTS CONNECT2D_BROWSER_TESTS)
    add_test(NAME browser.${name} COMMAND ${CONNECT2D_NODE} --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${name}.test.mjs)
  endforeach()
else()
  set(skip "echo 'SKIP: node not found; the browser tests need Node 20 or newer'; exit 77")
  add_test(NAME browser.install COMMAND sh -c "${skip}")
  foreach(name IN LISTS CONNECT2D_BROWSER_TESTS)
    add_test(NAME browser.${name} COMMAND sh -c "${skip}")
  endforeach()
endif()
set_tests_properties(browser.install PROPERTIES
  LABELS browser
  TIMEOUT 300
  SKIP_RETURN_CODE 77
  FIXTURES_SETUP connect2d_browser_deps)
# The tests run the daemon binary, so building the default target (which includes it) comes first.
foreach(name IN LISTS CONNECT2D_BROWSER_TESTS)
  set_tests_properties(browser.${name} PROPERTIES
    LABELS browser
    TIMEOUT 300
    SKIP_RETURN_CODE 77
    FIXTURES_REQUIRED connect2d_browser_deps
    RUN_SERIAL ON
    ENVIRONMENT "CONNECT2D_SERVER_BINARY=$<TARGET_FILE:connect2d-server>;CONNECT2D_BROWSER_DEPS=${CONNECT2D_BROWSER_DEPS};CONNECT2D_BROWSER_OUT=${CONNECT2D_BROWSER_OUT}")
endforeach()

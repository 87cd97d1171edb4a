# Runs the built connect2d binary as a user would: files, stdin, exit statuses, stderr.
add_executable(connect2d_cli_tests cli_test.cpp)
target_link_libraries(connect2d_cli_tests PRIVATE nlohmann_json::nlohmann_json connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_cli_tests PRIVATE
  CONNECT2D_CLI="$<TARGET_FILE:connect2d>"
  CONNECT2D_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(connect2d_cli_tests connect2d)
gtest_discover_tests(connect2d_cli_tests TEST_PREFIX "cli." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cli)

# connect2d::client against live daemons and small stub servers (retries, failover, timeouts,
# typed errors), the JSON round trip of results, and the command line's remote mode, whose output
# must match the local mode byte for byte.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_executable(connect2d_client_tests
  result_json_test.cpp
  client_test.cpp
  parity_test.cpp
)
target_include_directories(connect2d_client_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/sampling
                           ${PROJECT_SOURCE_DIR}/tests/video)
target_link_libraries(connect2d_client_tests PRIVATE connect2d::client connect2d::test_support connect2d::warnings
                      PkgConfig::HTTPLIB Threads::Threads opencv_core opencv_imgproc opencv_imgcodecs
                      GTest::gtest_main)
target_compile_definitions(connect2d_client_tests PRIVATE
  CONNECT2D_CLI="$<TARGET_FILE:connect2d>"
  CONNECT2D_SERVER_BINARY="$<TARGET_FILE:connect2d-server>"
  CONNECT2D_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(connect2d_client_tests connect2d connect2d-server)
gtest_discover_tests(connect2d_client_tests TEST_PREFIX "client." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS client TIMEOUT 120)

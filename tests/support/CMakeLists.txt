# Deterministic shape and sampling generators shared by the tests and the benchmark.
add_library(connect2d_test_support STATIC src/shapes.cpp src/quality.cpp)
add_library(connect2d::test_support ALIAS connect2d_test_support)
target_include_directories(connect2d_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(connect2d_test_support PUBLIC connect2d::core PRIVATE connect2d::warnings)

add_executable(connect2d_support_tests shapes_test.cpp)
target_link_libraries(connect2d_support_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main)
gtest_discover_tests(connect2d_support_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS support)

# The Daemon helper (daemon.hpp) runs the real connect2d-server binary.
add_executable(connect2d_daemon_helper_tests daemon_test.cpp)
target_link_libraries(connect2d_daemon_helper_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_daemon_helper_tests PRIVATE CONNECT2D_SERVER_BINARY="$<TARGET_FILE:connect2d-server>")
add_dependencies(connect2d_daemon_helper_tests connect2d-server)
gtest_discover_tests(connect2d_daemon_helper_tests TEST_PREFIX "support." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS support)

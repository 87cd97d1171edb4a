add_executable(connect2d_io_tests
  points_test.cpp
  json_test.cpp
  geojson_test.cpp
  svg_test.cpp
)
target_link_libraries(connect2d_io_tests PRIVATE connect2d::io connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_io_tests PRIVATE CONNECT2D_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(connect2d_io_tests TEST_PREFIX "io." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS io)

add_executable(connect2d_quality_tests quality_test.cpp)
target_link_libraries(connect2d_quality_tests PRIVATE connect2d::core connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_quality_tests PRIVATE CONNECT2D_SHARED_DATA="${CONNECT2D_SHARED_DATA}")
gtest_discover_tests(connect2d_quality_tests TEST_PREFIX "quality." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS quality)

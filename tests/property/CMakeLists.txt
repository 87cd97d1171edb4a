add_executable(connect2d_property_tests property_test.cpp)
target_link_libraries(connect2d_property_tests PRIVATE connect2d::core connect2d::test_support connect2d::warnings
                      GTest::gtest_main)
gtest_discover_tests(connect2d_property_tests TEST_PREFIX "property." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS property)

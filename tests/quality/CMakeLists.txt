add_executable(connect2d_quality_tests quality_test.cpp)
target_link_libraries(connect2d_quality_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_quality_tests PRIVATE CONNECT2D_SHARED_DATA="${CONNECT2D_SHARED_DATA}")
gtest_discover_tests(connect2d_quality_tests TEST_PREFIX "quality." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS quality)

# Random and rounded samples of generated curves, scored against their true polygons.
add_executable(connect2d_robustness_tests robustness_test.cpp)
target_link_libraries(connect2d_robustness_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main)
if(CONNECT2D_SANITIZE)
  target_compile_definitions(connect2d_robustness_tests PRIVATE CONNECT2D_SANITIZED=1)
endif()
gtest_discover_tests(connect2d_robustness_tests TEST_PREFIX "quality." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS quality)

# Mode::curves: generated drawings (seeded) and the public open-curve drawings.
add_executable(connect2d_open_curves_tests open_curves_test.cpp)
target_link_libraries(connect2d_open_curves_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_open_curves_tests PRIVATE CONNECT2D_SHARED_DATA="${CONNECT2D_SHARED_DATA}")
if(CONNECT2D_SANITIZE)
  target_compile_definitions(connect2d_open_curves_tests PRIVATE CONNECT2D_SANITIZED=1)
endif()
gtest_discover_tests(connect2d_open_curves_tests TEST_PREFIX "quality." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS quality)

# Stray points: found on generated curves with stray points added, never on the public sets.
add_executable(connect2d_outliers_tests outliers_test.cpp)
target_link_libraries(connect2d_outliers_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main)
target_compile_definitions(connect2d_outliers_tests PRIVATE CONNECT2D_SHARED_DATA="${CONNECT2D_SHARED_DATA}")
gtest_discover_tests(connect2d_outliers_tests TEST_PREFIX "quality." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS quality)

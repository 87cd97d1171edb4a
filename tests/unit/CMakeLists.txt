add_executable(connect2d_unit_tests
  predicates_test.cpp
  delaunay_test.cpp
  boundary_complex_test.cpp
  boundary_test.cpp
  stages_test.cpp
  reconstruct_test.cpp
  degenerate_test.cpp
  repair_test.cpp
  denoise_test.cpp
  open_curves_test.cpp
  outliers_test.cpp
  smooth_test.cpp
)
# GMP's rationals are the reference of the exact predicates' tests.
find_library(CONNECT2D_GMPXX gmpxx REQUIRED)
find_library(CONNECT2D_GMP gmp REQUIRED)
target_link_libraries(connect2d_unit_tests PRIVATE connect2d::test_support connect2d::warnings GTest::gtest_main
                                                   ${CONNECT2D_GMPXX} ${CONNECT2D_GMP})
# The smooth reading's test of a public set skips when the data is absent.
target_compile_definitions(connect2d_unit_tests PRIVATE CONNECT2D_SHARED_DATA="${CONNECT2D_SHARED_DATA}")
gtest_discover_tests(connect2d_unit_tests TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

# The tests whose inputs are large enough for the steps that run on several cores; the tsan preset
# runs them under ThreadSanitizer.
add_test(NAME unit.parallel
         COMMAND connect2d_unit_tests
                 --gtest_filter=Delaunay.LargeInputs*:Reconstruct.LargeRandomInput*:Reconstruct.CancelStopsALargeInputWhile*:Reconstruct.LargeInputsGive*:Outliers.OnlyAStray*:Smooth.EverySeedAndEngine*)
set_tests_properties(unit.parallel PROPERTIES LABELS "unit;parallel" TIMEOUT 900)

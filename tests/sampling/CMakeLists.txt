# connect2d::sampling: generated pictures with known shapes, hostile bytes, determinism, the
# decoders against OpenCV's, and a comparison with cv::findContours + cv::approxPolyDP; plus the
# image benchmark.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_executable(connect2d_sampling_tests
  sampling_test.cpp
  errors_test.cpp
  codecs_test.cpp
  comparison_test.cpp
  line_art_test.cpp
  noisy_masks_test.cpp
)
target_link_libraries(connect2d_sampling_tests PRIVATE connect2d::sampling connect2d::io connect2d::warnings
                      opencv_core opencv_imgproc opencv_imgcodecs GTest::gtest_main)
gtest_discover_tests(connect2d_sampling_tests TEST_PREFIX "sampling." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS sampling)

if(NOT CONNECT2D_BUILD_BENCHMARKS)
  return()
endif()

# Per-stage times for generated silhouettes and the frame rate of `connect2d video`.
add_executable(connect2d_image_bench image_bench.cpp)
target_link_libraries(connect2d_image_bench PRIVATE connect2d::sampling connect2d::warnings
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_compile_definitions(connect2d_image_bench PRIVATE CONNECT2D_CLI="$<TARGET_FILE:connect2d>")
add_dependencies(connect2d_image_bench connect2d)
if(NOT CONNECT2D_SANITIZE)
  target_compile_options(connect2d_image_bench PRIVATE -O3)
endif()

add_test(NAME image_bench_smoke COMMAND connect2d_image_bench --quick)
set_tests_properties(image_bench_smoke PROPERTIES LABELS bench TIMEOUT 300)

# The connect2d binary on generated pictures and videos: `connect2d image` and `connect2d video`
# run as a user would (spawned), their files, exit statuses and per-frame results.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_executable(connect2d_video_tests video_test.cpp image_cli_test.cpp)
target_include_directories(connect2d_video_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/sampling)
target_link_libraries(connect2d_video_tests PRIVATE connect2d::core nlohmann_json::nlohmann_json connect2d::warnings
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio GTest::gtest_main)
target_compile_definitions(connect2d_video_tests PRIVATE CONNECT2D_CLI="$<TARGET_FILE:connect2d>")
add_dependencies(connect2d_video_tests connect2d)
gtest_discover_tests(connect2d_video_tests TEST_PREFIX "video." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS video)

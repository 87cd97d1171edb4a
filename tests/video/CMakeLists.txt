# The connect2d binary on generated pictures and videos: `connect2d image` and `connect2d video`
# run as a user would (spawned), their files, exit statuses and per-frame results; `video --server`
# against a spawned connect2d-server.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_executable(connect2d_video_tests video_test.cpp image_cli_test.cpp)
target_include_directories(connect2d_video_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/sampling)
target_link_libraries(connect2d_video_tests PRIVATE connect2d::core nlohmann_json::nlohmann_json connect2d::warnings
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio GTest::gtest_main)
target_compile_definitions(connect2d_video_tests PRIVATE CONNECT2D_CLI="$<TARGET_FILE:connect2d>")
add_dependencies(connect2d_video_tests connect2d)
# The GeoJSON lines read by shapely too (tests/cli/geojson_consumer.py), with the system python3.
find_program(CONNECT2D_PYTHON3 NAMES python3 HINTS /usr/bin)
if(CONNECT2D_PYTHON3)
  target_compile_definitions(connect2d_video_tests PRIVATE
    CONNECT2D_GEOJSON_CONSUMER="${CONNECT2D_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/cli/geojson_consumer.py")
endif()
# `connect2d video --server` against the real daemon, when it is part of the build.
if(TARGET connect2d-server)
  target_compile_definitions(connect2d_video_tests PRIVATE CONNECT2D_SERVER_BIN="$<TARGET_FILE:connect2d-server>")
  add_dependencies(connect2d_video_tests connect2d-server)
endif()
gtest_discover_tests(connect2d_video_tests TEST_PREFIX "video." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS video)

# connect2d::video in-process, without the command.
add_executable(connect2d_video_library_tests library_test.cpp)
target_link_libraries(connect2d_video_library_tests PRIVATE connect2d::video nlohmann_json::nlohmann_json
                      connect2d::warnings GTest::gtest_main)
gtest_discover_tests(connect2d_video_library_tests TEST_PREFIX "video." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS video)

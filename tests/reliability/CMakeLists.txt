# Reliability tests: the real connect2d-server binary, started by connect2d::testing::Daemon and
# driven over real sockets. `reliability`: bad input and determinism (well under a minute);
# `soak`: load, overload and SIGTERM under load (CONNECT2D_SOAK_SECONDS, default 60, for the load run).
find_package(ZLIB REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

function(connect2d_reliability_target name)
  target_link_libraries(${name} PRIVATE connect2d::test_support connect2d::warnings nlohmann_json::nlohmann_json
                        opencv_core opencv_imgproc opencv_imgcodecs ZLIB::ZLIB Threads::Threads GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CONNECT2D_SERVER_BINARY="$<TARGET_FILE:connect2d-server>"
                             CONNECT2D_CLI_BINARY="$<TARGET_FILE:connect2d>")
  # Sanitized daemons use more memory and time; the soak widens its memory bound for them.
  if(CONNECT2D_SANITIZE)
    target_compile_definitions(${name} PRIVATE CONNECT2D_SANITIZED=1)
  endif()
  add_dependencies(${name} connect2d-server connect2d)
endfunction()

add_executable(connect2d_reliability_tests bad_input_test.cpp determinism_test.cpp)
connect2d_reliability_target(connect2d_reliability_tests)
gtest_discover_tests(connect2d_reliability_tests TEST_PREFIX "reliability." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS reliability TIMEOUT 120)

add_executable(connect2d_soak_tests soak_test.cpp)
connect2d_reliability_target(connect2d_soak_tests)
gtest_discover_tests(connect2d_soak_tests TEST_PREFIX "reliability." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS soak TIMEOUT 600)

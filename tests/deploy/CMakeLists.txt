# Checks of the deployment files (docker/, docker/k8s/, cmake/install.cmake): they parse and agree
# with each other and with the daemon; the installed programs and the runtime package list; nginx
# accepts docker/nginx.conf; and three daemons behind that nginx answer every request correctly while
# one of them is killed and restarted.
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(connect2d_deploy_support STATIC deploy_support.cpp dockerfile.cpp nginx_config.cpp)
target_include_directories(connect2d_deploy_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(connect2d_deploy_support PUBLIC yaml-cpp nlohmann_json::nlohmann_json GTest::gtest
                      PRIVATE connect2d::warnings)
target_compile_definitions(connect2d_deploy_support PUBLIC
  CONNECT2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CONNECT2D_SERVER_BINARY="$<TARGET_FILE:connect2d-server>"
  CONNECT2D_VERSION="${PROJECT_VERSION}")

# The files themselves, nginx, and the scale-out run (the daemons from the build tree).
add_executable(connect2d_deploy_tests dockerfile_test.cpp manifests_test.cpp nginx_test.cpp scale_out_test.cpp)
target_link_libraries(connect2d_deploy_tests PRIVATE connect2d_deploy_support connect2d::test_support connect2d::io
                      PkgConfig::HTTPLIB connect2d::warnings GTest::gtest_main)
add_dependencies(connect2d_deploy_tests connect2d-server)
gtest_discover_tests(connect2d_deploy_tests TEST_PREFIX "deploy." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS deploy TIMEOUT 300)

# The programs as the image gets them: installed with scripts/install.sh into a scratch prefix. The
# runtime package list is checked only in builds made like the image's (release preset, no
# sanitizers): other builds link other libraries.
add_executable(connect2d_deploy_install_tests install_test.cpp)
target_link_libraries(connect2d_deploy_install_tests PRIVATE connect2d_deploy_support connect2d::test_support
                      connect2d::warnings PkgConfig::HTTPLIB opencv_core opencv_imgproc opencv_imgcodecs
                      opencv_videoio GTest::gtest_main)
string(REPLACE ";" " " codec_sonames "${CONNECT2D_CODEC_SONAMES}")  # opened by the picture decoders
target_compile_definitions(connect2d_deploy_install_tests PRIVATE
  CONNECT2D_BUILD_DIR="${CMAKE_BINARY_DIR}"
  CONNECT2D_CODEC_SONAMES="${codec_sonames}"
  CONNECT2D_BUILT_AS_IMAGE=$<AND:$<CONFIG:Release>,$<NOT:$<BOOL:${CONNECT2D_SANITIZE}>>>)
add_dependencies(connect2d_deploy_install_tests connect2d-server connect2d)
gtest_discover_tests(connect2d_deploy_install_tests TEST_PREFIX "deploy." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS deploy TIMEOUT 300)

# The images built from docker/Dockerfile and run with podman: size, health, user, read-only root,
# HEALTHCHECK, drain on stop, three replicas behind nginx with one killed (scripts/container-test.sh).
# Skipped (exit status 77) where podman or root is missing, as in continuous integration. Alone:
# it builds the whole project inside the image. Only in the release build, once per test command
# (the image does not depend on how this tree was built).
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CONNECT2D_SANITIZE)
  add_test(NAME container.image COMMAND ${PROJECT_SOURCE_DIR}/scripts/container-test.sh)
  set_tests_properties(container.image PROPERTIES LABELS container SKIP_RETURN_CODE 77 TIMEOUT 2400 RUN_SERIAL TRUE)
endif()

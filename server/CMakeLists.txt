# connect2d-server: the HTTP daemon. A thin adapter over connect2d::core, connect2d::io and
# connect2d::sampling, built as a library (connect2d_server_lib) so that the tests can run it
# in-process, plus a small main.
find_package(PkgConfig REQUIRED)
# The Debian package ships cpp-httplib compiled; its pkg-config file carries the feature macros
# (OpenSSL, zlib, Brotli) that the header must see to match the library's layout.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(connect2d_server_lib
  src/config.cpp
  src/errors.cpp
  src/metrics.cpp
  src/connection.cpp
  src/openapi.cpp
  src/request.cpp
  src/server.cpp
)
add_library(connect2d::server ALIAS connect2d_server_lib)
target_include_directories(connect2d_server_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(connect2d_server_lib PUBLIC cxx_std_17)
target_link_libraries(connect2d_server_lib
  PUBLIC connect2d::core connect2d::io PkgConfig::HTTPLIB Threads::Threads
  PRIVATE connect2d::sampling connect2d::warnings)
target_compile_definitions(connect2d_server_lib PRIVATE CONNECT2D_VERSION="${PROJECT_VERSION}")

add_executable(connect2d-server src/main.cpp)
target_link_libraries(connect2d-server PRIVATE connect2d::server connect2d::warnings)

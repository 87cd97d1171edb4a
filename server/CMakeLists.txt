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
  src/memory.cpp
  src/metrics.cpp
  src/connection.cpp
  src/openapi.cpp
  src/request.cpp
  src/server.cpp
  src/static_files.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/static_files_data.cpp
)
add_library(connect2d::server ALIAS connect2d_server_lib)
target_include_directories(connect2d_server_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(connect2d_server_lib PUBLIC cxx_std_17)
target_link_libraries(connect2d_server_lib
  PUBLIC connect2d::core connect2d::io PkgConfig::HTTPLIB Threads::Threads
  PRIVATE connect2d::sampling connect2d::warnings)
target_compile_definitions(connect2d_server_lib PRIVATE CONNECT2D_VERSION="${PROJECT_VERSION}")

# The web page (client/web) and the JavaScript client (client/js), embedded as byte arrays so that
# the daemon serves them without files on disk. CONFIGURE_DEPENDS notices added or removed files;
# DEPENDS regenerates when one changes.
set(CONNECT2D_WEB_DIR "${PROJECT_SOURCE_DIR}/client/web")
file(GLOB_RECURSE connect2d_web_files CONFIGURE_DEPENDS "${CONNECT2D_WEB_DIR}/*")
file(GLOB connect2d_js_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/client/js/connect2d.js"
     "${PROJECT_SOURCE_DIR}/client/js/connect2d.d.ts")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/static_files_data.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/static_files_data.cpp
          -DWEB_DIR=${CONNECT2D_WEB_DIR} "-DJS_FILES=${connect2d_js_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/src/static_files.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/static_files.cmake ${connect2d_web_files} ${connect2d_js_files}
  COMMENT "Embedding the web page"
  VERBATIM)

add_executable(connect2d-server src/main.cpp)
target_link_libraries(connect2d-server PRIVATE connect2d::server connect2d::warnings)
target_compile_definitions(connect2d-server PRIVATE CONNECT2D_VERSION="${PROJECT_VERSION}")

# connect2d::client: requests to connect2d-server over cpp-httplib, answers parsed back into the
# core's value types. Used by the command line's remote mode; a library for other programs too.
add_library(connect2d_client
  src/server_url.cpp
  src/errors.cpp
  src/requests.cpp
  src/client.cpp
)
add_library(connect2d::client ALIAS connect2d_client)
target_include_directories(connect2d_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(connect2d_client PUBLIC cxx_std_17)
# cpp-httplib stays private: the public header has no HTTP types, so users need not see its
# feature macros (HTTPLIB comes from client/CMakeLists.txt).
target_link_libraries(connect2d_client
  PUBLIC connect2d::core connect2d::io connect2d::sampling nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB Threads::Threads connect2d::warnings)
set_target_properties(connect2d_client PROPERTIES POSITION_INDEPENDENT_CODE ON)

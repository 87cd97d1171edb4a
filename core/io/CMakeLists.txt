# connect2d::io: reading point sets and writing results (JSON, GeoJSON, SVG). Shared by the command
# line client and the server; it knows nothing about either.
add_library(connect2d_io
  src/points.cpp
  src/json.cpp
  src/result_json.cpp
  src/curve_roles.cpp
  src/geojson.cpp
  src/svg.cpp
)
add_library(connect2d::io ALIAS connect2d_io)
target_include_directories(connect2d_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(connect2d_io PUBLIC cxx_std_17)
target_link_libraries(connect2d_io
  PUBLIC connect2d::core nlohmann_json::nlohmann_json
  PRIVATE connect2d::warnings)
set_target_properties(connect2d_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

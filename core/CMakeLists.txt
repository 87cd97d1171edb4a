# connect2d::core: the pure geometry library (points in, curves out; no I/O).
add_library(connect2d_core
  src/types.cpp
  src/predicates.cpp
  src/triangulation.cpp
  src/insertion_order.cpp
  src/delaunay.cpp
  src/delaunay_subdiv2d.cpp
  src/delaunay_cgal.cpp
  src/boundary_complex.cpp
  src/boundary.cpp
  src/enclosing_boundary.cpp
  src/inflate.cpp
  src/sculpture.cpp
  src/refine.cpp
  src/smooth.cpp
  src/invariants.cpp
  src/open_curves.cpp
  src/reconstruct.cpp
  src/denoise.cpp
  src/outliers.cpp
  src/spatial_order.cpp
)
add_library(connect2d::core ALIAS connect2d_core)
target_include_directories(connect2d_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(connect2d_core PUBLIC cxx_std_17)
target_link_libraries(connect2d_core PRIVATE connect2d::warnings opencv_core opencv_imgproc)
set_target_properties(connect2d_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(CONNECT2D_WITH_CGAL)
  target_compile_definitions(connect2d_core PRIVATE CONNECT2D_HAVE_CGAL)
  target_link_libraries(connect2d_core PRIVATE CGAL::CGAL)
  # CGAL headers are not clean under the project's strict warnings.
  set_source_files_properties(src/delaunay_cgal.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow")
endif()
target_compile_definitions(connect2d_core PUBLIC
  $<$<BOOL:${CONNECT2D_WITH_CGAL}>:CONNECT2D_WITH_CGAL=1>)

add_subdirectory(io)
add_subdirectory(sampling)
add_subdirectory(video)

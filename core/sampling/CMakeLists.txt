# connect2d::sampling: points from pictures. Decodes an image (PNG, JPEG, BMP, TIFF, WebP), finds the
# boundaries of its objects (silhouette) or its edges, and samples them into an unorganised point
# set for the geometry core. The only part of the project that decodes images; connect2d::core
# stays free of codecs. Each format's library (libpng, libjpeg-turbo, libtiff, libwebp) is opened
# at run time on the first picture of that format (src/codecs/): a program that decodes nothing
# loads none of them, and OpenCV's imgcodecs, which links GDAL and about 140 libraries, is not used.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)

# The soname of a shared library file, for dlopen(): the same major version as the headers.
function(connect2d_soname library out)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${library} OUTPUT_VARIABLE dump RESULT_VARIABLE status)
  string(REGEX MATCH "SONAME +([^ \n]+)" match "${dump}")
  if(NOT status EQUAL 0 OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "cannot read the soname of ${library}")
  endif()
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
find_library(CONNECT2D_WEBP_LIBRARY NAMES webp HINTS ${WEBP_LIBRARY_DIRS} REQUIRED)
connect2d_soname("${PNG_LIBRARY_RELEASE}" CONNECT2D_PNG_SONAME)
if(NOT CONNECT2D_PNG_SONAME)
  connect2d_soname("${PNG_LIBRARY}" CONNECT2D_PNG_SONAME)
endif()
connect2d_soname("${JPEG_LIBRARY_RELEASE}" CONNECT2D_JPEG_SONAME)
connect2d_soname("${TIFF_LIBRARY_RELEASE}" CONNECT2D_TIFF_SONAME)
connect2d_soname("${CONNECT2D_WEBP_LIBRARY}" CONNECT2D_WEBP_SONAME)

add_library(connect2d_sampling
  src/options.cpp
  src/probe.cpp
  src/field.cpp
  src/silhouette.cpp
  src/edges.cpp
  src/sample.cpp
  src/json.cpp
  src/codecs/library.cpp
  src/codecs/codecs.cpp
  src/codecs/png.cpp
  src/codecs/jpeg.cpp
  src/codecs/tiff.cpp
  src/codecs/webp.cpp
  src/codecs/bmp.cpp
)
add_library(connect2d::sampling ALIAS connect2d_sampling)
target_include_directories(connect2d_sampling PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(connect2d_sampling PUBLIC cxx_std_17)
# opencv_core is public for the cv::Mat overloads in connect2d/sampling/opencv.hpp.
target_link_libraries(connect2d_sampling
  PUBLIC connect2d::core connect2d::io opencv_core
  PRIVATE connect2d::warnings opencv_imgproc ${CMAKE_DL_LIBS})
# The codecs' headers for their declarations, not their libraries.
target_include_directories(connect2d_sampling PRIVATE ${PNG_INCLUDE_DIRS} ${JPEG_INCLUDE_DIRS} ${TIFF_INCLUDE_DIRS}
                           ${WEBP_INCLUDE_DIRS})
set_source_files_properties(src/codecs/png.cpp PROPERTIES COMPILE_DEFINITIONS CONNECT2D_PNG_SONAME="${CONNECT2D_PNG_SONAME}")
set_source_files_properties(src/codecs/jpeg.cpp PROPERTIES COMPILE_DEFINITIONS CONNECT2D_JPEG_SONAME="${CONNECT2D_JPEG_SONAME}")
set_source_files_properties(src/codecs/tiff.cpp PROPERTIES COMPILE_DEFINITIONS CONNECT2D_TIFF_SONAME="${CONNECT2D_TIFF_SONAME}")
set_source_files_properties(src/codecs/webp.cpp PROPERTIES COMPILE_DEFINITIONS CONNECT2D_WEBP_SONAME="${CONNECT2D_WEBP_SONAME}")
# For the tests: which libraries the decoders open.
set(CONNECT2D_CODEC_SONAMES ${CONNECT2D_PNG_SONAME} ${CONNECT2D_JPEG_SONAME} ${CONNECT2D_TIFF_SONAME}
    ${CONNECT2D_WEBP_SONAME} CACHE INTERNAL "sonames the picture decoders open")
set_target_properties(connect2d_sampling PROPERTIES POSITION_INDEPENDENT_CODE ON)

cmake_minimum_required(VERSION 3.21)
project(connect2d VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Closed boundaries through unorganised 2D points (Connect2D)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CONNECT2D_WITH_CGAL "Build the CGAL Delaunay engine (GPL-3; exact predicates, fast on large inputs)" ON)
option(CONNECT2D_BUILD_TESTS "Build the test suite" ON)
option(CONNECT2D_BUILD_BENCHMARKS "Build the benchmark binary" ON)
set(CONNECT2D_SANITIZE OFF CACHE STRING
    "Sanitizers: OFF, ON or address (AddressSanitizer and UndefinedBehaviorSanitizer), thread (ThreadSanitizer)")
set_property(CACHE CONNECT2D_SANITIZE PROPERTY STRINGS OFF ON address thread)
option(CONNECT2D_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)

if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# Warnings and sanitizers live on interface targets so every binary of the project gets the same.
add_library(connect2d_warnings INTERFACE)
add_library(connect2d::warnings ALIAS connect2d_warnings)
target_compile_options(connect2d_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

# Sanitizer builds are lightly optimised with line tables only: enough for exact reports and fast
# enough tests, at a fraction of the compile time of -O2 -g.
if(CONNECT2D_SANITIZE STREQUAL "thread")
  add_compile_options(-O1 -g1 -fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(CONNECT2D_SANITIZE)
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(nlohmann_json 3.11 REQUIRED)
if(CONNECT2D_WITH_CGAL)
  find_package(CGAL 5 REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(client)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()

if(CONNECT2D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONNECT2D_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/install.cmake)
  include(cmake/install.cmake)
endif()

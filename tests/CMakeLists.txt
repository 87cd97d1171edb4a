find_package(GTest REQUIRED)

# Test sources are mostly gtest and nlohmann-json templates: optimising and instrumenting them takes
# most of the build's time and buys nothing, since the code under test keeps its own flags. The
# benchmarks set their own optimisation level.
if(CONNECT2D_SANITIZE)
  add_compile_options(-O0)
else()
  add_compile_options(-O1)
endif()
include(GoogleTest)

# Where the public benchmark data lives; tests that need it skip when it is absent.
set(CONNECT2D_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Public benchmark point sets")

foreach(dir support unit property io cli server quality bench sampling video client js browser deploy reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

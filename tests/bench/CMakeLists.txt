# Scaling benchmark (plain binary: it forks a child per configuration to measure peak memory).
if(NOT CONNECT2D_BUILD_BENCHMARKS)
  return()
endif()

add_executable(connect2d_bench bench.cpp bare_cgal.cpp)
target_link_libraries(connect2d_bench PRIVATE connect2d::test_support connect2d::core connect2d::warnings
                      nlohmann_json::nlohmann_json)
target_compile_options(connect2d_bench PRIVATE -O3)
if(CONNECT2D_WITH_CGAL)
  target_compile_definitions(connect2d_bench PRIVATE CONNECT2D_BENCH_HAVE_CGAL)
  target_link_libraries(connect2d_bench PRIVATE CGAL::CGAL)
  # CGAL headers are not clean under the project's strict warnings.
  set_source_files_properties(bare_cgal.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow")
  # The whole-process baseline of scripts/bench-whole.sh.
  add_executable(connect2d_parse_and_triangulate parse_and_triangulate.cpp)
  target_link_libraries(connect2d_parse_and_triangulate PRIVATE CGAL::CGAL connect2d::warnings)
  target_compile_options(connect2d_parse_and_triangulate PRIVATE -O3 -Wno-conversion -Wno-shadow)
endif()

# Keeps the binary from rotting: a fast run over the small sizes.
add_test(NAME bench_smoke COMMAND connect2d_bench --quick --max 10000 --repeat 1)
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300)

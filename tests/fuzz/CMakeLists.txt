# libFuzzer targets for every parser and for reconstruct(), with ctest entries that replay the
# seed corpus (deterministic) and fuzz each target for a bounded time (CONNECT2D_FUZZ_SECONDS,
# default 30). Configure with the `fuzz` preset: clang, CONNECT2D_SANITIZE=ON (ASan + UBSan).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CONNECT2D_BUILD_FUZZERS needs clang (libFuzzer); use the fuzz preset")
endif()

# The server's request parser, without the HTTP parts of the server library (and without
# compiling them).
add_library(connect2d_request_parser STATIC
  ${PROJECT_SOURCE_DIR}/server/src/request.cpp
  ${PROJECT_SOURCE_DIR}/server/src/errors.cpp)
target_include_directories(connect2d_request_parser PUBLIC ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(connect2d_request_parser PUBLIC connect2d::io connect2d::sampling PRIVATE connect2d::warnings)

# Coverage instrumentation for the code under test, not only for the fuzz targets: without it
# libFuzzer sees no new paths in the parsers and the geometry and mutates blindly. The callbacks
# come from the fuzzer runtime (and the sanitizer runtimes), so other executables that link these
# libraries in the same build need a sanitizer: the fuzz preset builds only the fuzz targets.
foreach(library connect2d_core connect2d_io connect2d_sampling connect2d_request_parser)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_custom_target(connect2d_fuzzers)

set(CONNECT2D_FUZZ_SECONDS 30 CACHE STRING
    "Default fuzzing time per target in seconds (the environment variable of the same name overrides it when ctest runs)")

# name: target name suffix; max_len: largest input; then the libraries it links.
function(connect2d_add_fuzzer name max_len)
  set(target connect2d_fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE ${ARGN} connect2d::warnings)
  add_dependencies(connect2d_fuzzers ${target})

  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  if(NOT EXISTS ${dict})
    set(dict "")
  endif()
  set(common -DFUZZER=$<TARGET_FILE:${target}> -DCORPUS=${corpus} -DDICT=${dict} -DMAX_LEN=${max_len}
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  add_test(NAME fuzz.replay.${name}
           COMMAND ${CMAKE_COMMAND} ${common} -DMODE=replay -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS "fuzz;fuzz_replay" TIMEOUT 300)
  add_test(NAME fuzz.run.${name}
           COMMAND ${CMAKE_COMMAND} ${common} -DMODE=fuzz -DSECONDS=${CONNECT2D_FUZZ_SECONDS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  # The script bounds the run itself (SECONDS plus a margin); this is the backstop.
  set_tests_properties(fuzz.run.${name} PROPERTIES LABELS fuzz TIMEOUT 7200)
endfunction()

connect2d_add_fuzzer(request 16384 connect2d_request_parser)
connect2d_add_fuzzer(points 16384 connect2d::io)
connect2d_add_fuzzer(image 32768 connect2d::sampling)
connect2d_add_fuzzer(reconstruct 8192 connect2d::core)

# Runs one libFuzzer target for ctest. cmake -DFUZZER=... -DCORPUS=... -DWORK_DIR=... -DMAX_LEN=...
# [-DDICT=...] -DMODE=replay|fuzz [-DSECONDS=...] -P run_fuzzer.cmake
#
# replay: runs every seed file once, in a fixed order, so that a regression is caught
#         deterministically.
# fuzz:   fuzzes for SECONDS (the environment variable CONNECT2D_FUZZ_SECONDS overrides it) on a
#         copy of the seed corpus in WORK_DIR, never in the source tree; crashing, hanging and
#         leaking inputs are saved to WORK_DIR/artifacts and named in the output.
# Fails on any crash, timeout, leak, out-of-memory or sanitizer report.
cmake_minimum_required(VERSION 3.21)

foreach(var FUZZER CORPUS WORK_DIR MAX_LEN MODE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzzer.cmake: ${var} is not set")
  endif()
endforeach()

set(artifacts ${WORK_DIR}/artifacts/)
file(MAKE_DIRECTORY ${artifacts})
# Inputs saved by earlier runs stay (they may be all that is left of a failure); only new ones
# are reported.
set(artifact_patterns ${artifacts}crash-* ${artifacts}timeout-* ${artifacts}leak-* ${artifacts}oom-*)
file(GLOB before LIST_DIRECTORIES false ${artifact_patterns})
# Per-input limits: a hang is an input that takes longer than this many seconds.
set(options -timeout=20 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=${MAX_LEN} -detect_leaks=1
            -artifact_prefix=${artifacts})
# Stack traces for UBSan; halt at the first report (the build sets -fno-sanitize-recover too).
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=0:allocator_may_return_null=1")

file(GLOB seeds LIST_DIRECTORIES false ${CORPUS}/*)
list(SORT seeds)

if(MODE STREQUAL "replay")
  if(NOT seeds)
    message(FATAL_ERROR "no seed files in ${CORPUS}")
  endif()
  list(LENGTH seeds count)
  message(STATUS "replaying ${count} seed inputs from ${CORPUS}")
  execute_process(COMMAND ${FUZZER} ${options} -runs=1 ${seeds}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT 280)
  set(bound "")
else()
  if(DEFINED ENV{CONNECT2D_FUZZ_SECONDS})
    set(SECONDS $ENV{CONNECT2D_FUZZ_SECONDS})
  endif()
  if(NOT SECONDS MATCHES "^[0-9]+$" OR SECONDS EQUAL 0)
    message(FATAL_ERROR "CONNECT2D_FUZZ_SECONDS must be a positive whole number of seconds, not '${SECONDS}'")
  endif()
  # A fresh copy of the seeds each run, so results do not depend on earlier runs.
  set(work_corpus ${WORK_DIR}/corpus)
  file(REMOVE_RECURSE ${work_corpus})
  file(MAKE_DIRECTORY ${work_corpus})
  if(seeds)
    file(COPY ${seeds} DESTINATION ${work_corpus})
  endif()
  if(DICT)
    list(APPEND options -dict=${DICT})
  endif()
  math(EXPR bound "${SECONDS} + 120")
  message(STATUS "fuzzing ${FUZZER} for ${SECONDS} s on ${work_corpus}")
  # -seed fixed, so a failure in CI can be reproduced with the same command; the corpus copy
  # and the timing still make runs differ, which is what fuzzing needs.
  execute_process(COMMAND ${FUZZER} ${options} -max_total_time=${SECONDS} -print_final_stats=1 -seed=1
                          ${work_corpus}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT ${bound})
endif()

# libFuzzer's output goes to the log; keep only the interesting part when it is long.
string(LENGTH "${out}" out_length)
if(out_length GREATER 20000)
  string(SUBSTRING "${out}" 0 4000 head)
  math(EXPR tail_start "${out_length} - 12000")
  string(SUBSTRING "${out}" ${tail_start} -1 tail)
  message("${head}\n[...]\n${tail}")
else()
  message("${out}")
endif()

file(GLOB found LIST_DIRECTORIES false ${artifact_patterns})
if(before)
  list(REMOVE_ITEM found ${before})
endif()
set(reports "")
foreach(pattern "ERROR: AddressSanitizer" "ERROR: LeakSanitizer" "runtime error:" "ERROR: libFuzzer"
        "==ERROR" "WARNING: ThreadSanitizer")
  string(FIND "${out}" "${pattern}" at)
  if(NOT at EQUAL -1)
    list(APPEND reports "${pattern}")
  endif()
endforeach()

if(NOT rc EQUAL 0 OR reports)
  set(message "fuzzer failed (exit status: ${rc}")
  if(reports)
    string(APPEND message "; reports: ${reports}")
  endif()
  string(APPEND message ")")
  foreach(file IN LISTS found)
    string(APPEND message "\n  failing input saved as ${file}\n  reproduce: ${FUZZER} ${file}")
  endforeach()
  message(FATAL_ERROR "${message}")
endif()

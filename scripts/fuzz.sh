#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer and UndefinedBehaviorSanitizer) and runs
# them: each seed corpus replayed once, then each target fuzzed for SECONDS (default 30) on a
# copy of its corpus in build/fuzz. Failing inputs are saved under build/fuzz/tests/fuzz/work/
# and named in the output. Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -gt 0 ]; then
  case "$1" in
    '' | *[!0-9]* | 0) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2 ;;
  esac
  export CONNECT2D_FUZZ_SECONDS="$1"
fi
cmake --preset fuzz
cmake --build --preset fuzz
# The replays first, so that a known failing input stops the run before minutes of fuzzing.
ctest --preset fuzz -L fuzz_replay
ctest --preset fuzz -LE fuzz_replay -j "$(nproc)" --verbose

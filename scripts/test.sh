#!/usr/bin/env bash
# Sets up the machine, builds, and runs the whole test suite: the release build; the same tests
# under AddressSanitizer and UndefinedBehaviorSanitizer; the daemon's concurrency tests under
# ThreadSanitizer; and the fuzz targets, each for CONNECT2D_FUZZ_SECONDS (default 30).
# Usage: scripts/test.sh [release|asan|tsan|fuzz|nocgal|debug ...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(release asan tsan fuzz)
for preset in "${presets[@]}"; do
  echo "== $preset ($(date -u +%H:%M:%S))"
  if [ "$preset" = fuzz ]; then
    scripts/fuzz.sh
  else
    scripts/build.sh "$preset"
    ctest --preset "$preset" -j "$(nproc)"
  fi
done
echo "== all passed ($(date -u +%H:%M:%S))"

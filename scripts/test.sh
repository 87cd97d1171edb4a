#!/usr/bin/env bash
# Sets up the machine, builds, and runs the whole test suite: the release build, then the same
# tests under AddressSanitizer and UndefinedBehaviorSanitizer. Usage: scripts/test.sh [preset...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(release asan)
for preset in "${presets[@]}"; do
  echo "== $preset"
  scripts/build.sh "$preset"
  ctest --preset "$preset" -j "$(nproc)"
done

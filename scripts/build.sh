#!/usr/bin/env bash
# Configures and builds one preset (default: release): everything, or only the targets named.
# Usage: scripts/build.sh [release|debug|asan|tsan|fuzz|nocgal [TARGET...]]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
[ $# -gt 0 ] && shift
cmake --preset "$preset" >/dev/null
if [ $# -gt 0 ]; then
  cmake --build --preset "$preset" -j "$(nproc)" --target "$@"
else
  cmake --build --preset "$preset" -j "$(nproc)"
fi

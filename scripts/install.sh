#!/usr/bin/env bash
# Installs the programs, documentation and licence from a build directory into a prefix (stripped).
# The container image and the tests in tests/deploy both install through this script.
# Usage: scripts/install.sh PREFIX [BUILD_DIR]   (BUILD_DIR defaults to build/release)
set -euo pipefail
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: scripts/install.sh PREFIX [BUILD_DIR]" >&2
  exit 2
fi
prefix="$1"
build="${2:-$(dirname "$0")/../build/release}"
cmake --install "$build" --prefix "$prefix" --strip

#!/usr/bin/env bash
# Sets up the machine, builds the release preset and runs connect2d on an example point set:
# prints the boundary as JSON and writes a picture to build/example.svg.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
input="${1:-tests/data/example-star.txt}"
build/release/bin/connect2d reconstruct "$input" --stages --svg build/example.svg --pretty
echo "picture written to build/example.svg" >&2

#!/usr/bin/env bash
# Sets up the machine, builds the release preset, reconstructs an example point set (JSON on
# standard output, a picture in build/example.svg), then runs the HTTP daemon connect2d-server in the
# foreground on 127.0.0.1:8080 until Ctrl-C or SIGTERM. Arguments go to the daemon
# (see build/release/bin/connect2d-server --help), e.g. scripts/run.sh --port 9000.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
build/release/bin/connect2d reconstruct tests/data/example-star.txt --stages --svg build/example.svg --pretty
echo "picture written to build/example.svg" >&2
port=8080  # the daemon's default, unless the arguments give another
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  case "${args[i]}" in
    --port) port="${args[i + 1]:-$port}" ;;
    --port=*) port="${args[i]#--port=}" ;;
  esac
done
echo "starting connect2d-server; try: curl -s localhost:$port/healthz" >&2
exec build/release/bin/connect2d-server "$@"

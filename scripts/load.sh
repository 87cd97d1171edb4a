#!/usr/bin/env bash
# Load test of connect2d-server: starts the daemon on a free port, POSTs a 100-point and a
# 10,000-point closed curve with wrk (32 connections, a fixed duration each), and prints requests
# per second, latency percentiles and the daemon's resident memory before and after.
#
# Usage: scripts/load.sh [--duration SECONDS] [--connections N] [--wrk-threads N] [--threads N]
#   --duration     seconds per point-set size (default 10; 60 to check that memory stays flat)
#   --connections  concurrent connections (default 32)
#   --wrk-threads  wrk's threads (default 1: on a small machine wrk competes with the daemon)
#   --threads      daemon worker threads (default: the daemon's own default, the number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."

duration=10
connections=32
wrk_threads=1
server_threads=""
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --connections) connections="$2"; shift 2 ;;
    --wrk-threads) wrk_threads="$2"; shift 2 ;;
    --threads) server_threads="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "load.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

command -v wrk >/dev/null || { echo "load.sh: wrk is missing; run scripts/setup.sh" >&2; exit 1; }
bin=build/release/bin/connect2d-server
if [ ! -x "$bin" ]; then
  cmake --preset release >/dev/null
  cmake --build --preset release --target connect2d-server
fi

work="$(mktemp -d)"
pid=""
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

# Request bodies: points on a closed, wavy curve.
make_body() {
  awk -v n="$1" 'BEGIN {
    pi = atan2(0, -1); printf "{\"points\":[";
    for (i = 0; i < n; i++) {
      a = 2 * pi * i / n; r = 100 + 10 * sin(5 * a);
      printf "%s[%.6f,%.6f]", (i ? "," : ""), r * cos(a), r * sin(a);
    }
    printf "]}";
  }' > "$2"
}
make_body 100 "$work/p100.json"
make_body 10000 "$work/p10000.json"

cat > "$work/post.lua" <<'LUA'
local f = assert(io.open(os.getenv("CONNECT2D_BODY"), "rb"))
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"

function done(summary, latency, requests)
  local e = summary.errors
  io.write(string.format("RESULT requests=%d rps=%.0f p50_ms=%.2f p90_ms=%.2f p99_ms=%.2f socket_errors=%d non_2xx=%d\n",
    summary.requests, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(90) / 1000, latency:percentile(99) / 1000,
    e.connect + e.read + e.write + e.timeout, e.status))
end
LUA

args=(--port 0 --log-format json)
[ -n "$server_threads" ] && args+=(--threads "$server_threads")
"$bin" "${args[@]}" 2> "$work/server.log" &
pid=$!
port=""
daemon_pid=""
for _ in $(seq 1 100); do
  # The first line is {"address": ..., "event": "listening", "pid": ...}; wait until it is complete.
  first="$(head -1 "$work/server.log")"
  port="$(printf '%s' "$first" | sed -n 's/.*"address":"http:\/\/[^"]*:\([0-9]*\)".*/\1/p')"
  daemon_pid="$(printf '%s' "$first" | sed -n 's/.*"pid":\([0-9]*\).*/\1/p')"
  [ -n "$port" ] && [ -n "$daemon_pid" ] && break
  sleep 0.1
done
[ -n "$port" ] && [ -n "$daemon_pid" ] || { echo "load.sh: the daemon did not start:" >&2; cat "$work/server.log" >&2; exit 1; }
rss() { awk '/^VmRSS/ {print $2 " kB"}' "/proc/$daemon_pid/status"; }

url="http://127.0.0.1:$port/v1/reconstruct"
echo "connect2d-server on port $port (pid $daemon_pid), $(nproc) cores shared by the daemon and wrk"
echo "wrk: $wrk_threads thread(s), $connections connections, ${duration}s per size"
echo "daemon RSS at start: $(rss)"
for n in 100 10000; do
  # A short warm-up, so that the measured run does not include first-call costs.
  CONNECT2D_BODY="$work/p$n.json" wrk -t1 -c4 -d1s -s "$work/post.lua" "$url" >/dev/null
  before="$(rss)"
  line="$(CONNECT2D_BODY="$work/p$n.json" wrk -t"$wrk_threads" -c"$connections" -d"${duration}s" --timeout 10s \
          -s "$work/post.lua" "$url" | grep '^RESULT')"
  after="$(rss)"
  printf '%6s points: %s\n' "$n" "${line#RESULT }"
  printf '%6s         RSS before %s, after %s\n' "" "$before" "$after"
done
echo "daemon RSS at end: $(rss)"
kill -TERM "$pid"
wait "$pid" && echo "daemon drained and exited 0" || echo "daemon exited with status $?"
pid=""

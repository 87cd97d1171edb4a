#!/usr/bin/env bash
# Builds docker/Dockerfile with podman and runs the images for real: the daemon's health, a
# reconstruction of points and of a picture, the numeric non-root user, the read-only root, the
# HEALTHCHECK, the image sizes (the daemon's at most 250 MB), that `podman stop` drains a request
# in flight and exits 0, and three replicas behind nginx (docker/nginx.conf) with one killed under
# load: every answer comes, and the worst latency stays within 250 ms of the worst before the kill.
#
# Exits 77 (ctest's skip) when podman or root is missing. The base images are made once by
# scripts/container-base.sh and kept in podman's storage; the build stage's package layer is
# cached by podman too, so a run after a source change costs the compile and the tests.
# Usage: scripts/container-test.sh          (label "container": ctest -L container)
#        CONNECT2D_CONTAINER_BUILD=0 scripts/container-test.sh   tests the images already built
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/podman-env.sh
source scripts/podman-env.sh
for tool in curl python3 nginx; do
  command -v "$tool" >/dev/null || { echo "container test: $tool is missing" >&2; exit 77; }
done

version=$(sed -n 's/^project(connect2d VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
image="connect2d:$version"
video_image="connect2d-video:$version"
run_id="c2d-test-$$"
work=$(mktemp -d /var/tmp/connect2d-container-test.XXXXXX)
nginx_pid=""
cleanup() {
  [ -n "$nginx_pid" ] && kill "$nginx_pid" 2>/dev/null || true
  podman ps -a --filter "label=$run_id" -q | xargs -r podman rm -f -t 0 >/dev/null 2>&1 || true
  podman network rm -f "$run_id" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "container test FAILED: $*" >&2; exit 1; }
step() { echo "== $* ($(date -u +%H:%M:%S))"; }

step "base images"
scripts/container-base.sh

step "build $image and $video_image"
start=$(date +%s)
if [ "${CONNECT2D_CONTAINER_BUILD:-1}" = 0 ]; then
  podman image exists "$image" && podman image exists "$video_image" || fail "CONNECT2D_CONTAINER_BUILD=0 without built images"
  echo "not built: testing the images made $(podman image inspect -f '{{.Created}}' "$image")"
else
  # The images this build replaces, removed afterwards: a build after a source change leaves a new
  # 3 GB build stage. The build stage is tagged so that it stays the cache of the next build
  # (`podman image prune` would remove it with the package layer below it).
  replaced=()
  for reference in connect2d-build:cache "$image" "$video_image"; do
    replaced+=("$(podman image inspect -f '{{.Id}}' "$reference" 2>/dev/null || true)")
  done
  podman build --pull=never -q -f docker/Dockerfile --target build -t connect2d-build:cache . >"$work/build.log" 2>&1 ||
    { tail -n 40 "$work/build.log" >&2; fail "podman build --target build"; }
  podman build --pull=never -q -f docker/Dockerfile -t "$image" . >>"$work/build.log" 2>&1 ||
    { tail -n 40 "$work/build.log" >&2; fail "podman build"; }
  podman build --pull=never -q -f docker/Dockerfile --target video -t "$video_image" . >>"$work/build.log" 2>&1 ||
    { tail -n 40 "$work/build.log" >&2; fail "podman build --target video"; }
  current=" $(podman image inspect -f '{{.Id}}' connect2d-build:cache "$image" "$video_image" | tr '\n' ' ')"
  for id in "${replaced[@]}"; do
    [ -n "$id" ] && [[ "$current" != *" $id "* ]] && podman rmi "$id" >/dev/null 2>&1 || true
  done
fi
echo "built in $(( $(date +%s) - start )) s"

size=$(podman image inspect -f '{{.Size}}' "$image")
video_size=$(podman image inspect -f '{{.Size}}' "$video_image")
base_size=$(podman image inspect -f '{{.Size}}' debian:12-slim)
echo "image sizes: $image $((size / 1000000)) MB, $video_image $((video_size / 1000000)) MB, debian:12-slim $((base_size / 1000000)) MB"
[ "$size" -le 250000000 ] || fail "$image is $((size / 1000000)) MB, above 250 MB"
podman image inspect -f '{{json .Config.Healthcheck}}' "$image" | grep -q 'connect2d' ||
  fail "the image has no HEALTHCHECK (built in the OCI format?)"
user=$(podman image inspect -f '{{.Config.User}}' "$image")
[[ "$user" =~ ^[1-9][0-9]*:[1-9][0-9]*$ ]] || fail "the image's user is '$user', not a numeric non-root uid:gid"

# A daemon with the settings of docker/compose.yaml: read-only root, no capabilities.
run_daemon() {  # name, extra podman run arguments...
  local name="$1"
  shift
  # Without systemd, podman says it cannot add a timer for the health check, which it then runs
  # only when asked (podman healthcheck run): that message goes to the log, not the terminal.
  podman run -d --name "$name" --label "$run_id" --read-only --cap-drop ALL \
    --security-opt no-new-privileges "$@" "$image" >/dev/null 2>>"$work/podman.log"
}
wait_healthy() {  # url
  for _ in $(seq 1 100); do
    curl -sf -o /dev/null "$1/healthz" && return 0
    sleep 0.1
  done
  return 1
}

step "one container"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
run_daemon "$run_id-one" -p "127.0.0.1:$port:8080"
url="http://127.0.0.1:$port"
wait_healthy "$url" || { podman logs "$run_id-one" >&2; fail "/healthz does not answer"; }
curl -sf "$url/healthz" | grep -q '"status"' || fail "/healthz"
answer=$(curl -sf "$url/v1/reconstruct" -H 'Content-Type: application/json' \
  -d '{"points": [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 1.2]]}') || fail "a reconstruction"
echo "$answer" | grep -q '"curves"' || fail "a reconstruction: $answer"
python3 - "$work/disc.bmp" <<'PY'
import struct, sys
w = h = 64
rows = b"".join(bytes(255 if (x - 32) ** 2 + (y - 32) ** 2 < 400 else 0 for x in range(w)) for y in range(h))
palette = b"".join(bytes([i, i, i, 0]) for i in range(256))
offset = 14 + 40 + len(palette)
header = struct.pack("<2sIHHI", b"BM", offset + len(rows), 0, 0, offset)
info = struct.pack("<IiiHHIIiiII", 40, w, h, 1, 8, 0, len(rows), 2835, 2835, 256, 0)
open(sys.argv[1], "wb").write(header + info + palette + rows)
PY
curl -sf "$url/v1/reconstruct/image" -H 'Content-Type: image/bmp' --data-binary "@$work/disc.bmp" | grep -q '"curves"' ||
  fail "a picture (BMP)"
podman exec "$run_id-one" connect2d --version >/dev/null || fail "connect2d in the image"
uid=$(podman exec "$run_id-one" sh -c 'id -u')
[ "$uid" = "${user%%:*}" ] || fail "the daemon runs as uid $uid"
if podman exec "$run_id-one" sh -c 'touch /usr/local/bin/x' 2>/dev/null; then fail "the root file system is writable"; fi
podman healthcheck run "$run_id-one" >/dev/null || fail "podman healthcheck run"
echo "health, reconstruction, picture, uid $uid, read-only root, HEALTHCHECK: ok"

# A large request in flight while podman stops the container: it gets its answer, the daemon
# exits 0 (SIGTERM, drained), well before podman's SIGKILL.
python3 -c 'import json, random; random.seed(7); print(json.dumps({"points": [[random.random(), random.random()] for _ in range(300000)]}))' >"$work/large.json"
curl -s -o "$work/large.out" -w '%{http_code}' "$url/v1/reconstruct" -H 'Content-Type: application/json' \
  --data-binary "@$work/large.json" >"$work/large.status" &
curl_pid=$!
sleep 1.5
stop_start=$(date +%s.%N)
podman stop -t 30 "$run_id-one" >/dev/null 2>>"$work/podman.log"
stop_end=$(date +%s.%N)
wait "$curl_pid" || true
status=$(podman inspect -f '{{.State.ExitCode}}' "$run_id-one")
echo "stop with a 300,000-point request in flight: answer $(cat "$work/large.status"), exit status $status," \
  "stopped in $(python3 -c "print(round($stop_end - $stop_start, 2))") s"
[ "$(cat "$work/large.status")" = 200 ] || fail "the request in flight got $(cat "$work/large.status")"
[ "$status" = 0 ] || { podman logs "$run_id-one" | tail -n 5 >&2; fail "exit status $status after podman stop"; }

step "$video_image"
video_help=$(podman run --rm --read-only --cap-drop ALL "$video_image" --help 2>&1) || true
grep -q 'usage: connect2d video' <<<"$video_help" || fail "connect2d video in $video_image: $video_help"

step "three replicas behind nginx, one killed under load"
podman network create "$run_id" >/dev/null
for i in 1 2 3; do run_daemon "$run_id-replica-$i" --network "$run_id" -e CONNECT2D_THREADS=2 -e CONNECT2D_QUEUE=64; done
servers=""
addresses=()
for i in 1 2 3; do
  address=$(podman inspect -f "{{(index .NetworkSettings.Networks \"$run_id\").IPAddress}}" "$run_id-replica-$i")
  addresses+=("$address")
  wait_healthy "http://$address:8080" || fail "replica $i does not answer on $address"
  servers+="        server $address:8080 max_fails=1 fail_timeout=10s;\n"
done
# docker/nginx.conf with the replicas' addresses, a local port and local paths.
nginx_port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
sed -e '/^user /d' -e "s|^pid .*|pid $work/nginx.pid;|" -e "s|error_log /dev/stderr|error_log $work/nginx-error.log|" \
    -e "s|access_log /dev/stdout|access_log $work/nginx-access.log|" -e "s|listen 80;|listen 127.0.0.1:$nginx_port;|" \
    -e "s|^\(\s*\)server connect2d:8080 .*|$servers|" docker/nginx.conf >"$work/nginx.conf"
grep -c "server .*:8080" "$work/nginx.conf" | grep -qx 3 || fail "the adapted nginx.conf has no three replicas"
mkdir -p "$work/nginx-temp"
nginx -p "$work/nginx-temp" -c "$work/nginx.conf" -g 'daemon off;' &
nginx_pid=$!
wait_healthy_proxy() { for _ in $(seq 1 50); do curl -sf -o /dev/null "http://127.0.0.1:$nginx_port/nginx-health" && return 0; sleep 0.1; done; return 1; }
wait_healthy_proxy || fail "nginx does not start: $(cat "$work/nginx-error.log" 2>/dev/null)"

# Four clients, each request timed; a replica is killed after the first phase.
load() {  # phase seconds
  local end=$(( $(date +%s) + $2 ))
  local clients=()
  for c in 1 2 3 4; do
    (while [ "$(date +%s)" -lt "$end" ]; do
       curl -s -o /dev/null -w "%{http_code} %{time_total}\n" "http://127.0.0.1:$nginx_port/v1/reconstruct" \
         -H 'Content-Type: application/json' -d '{"points": [[0, 0], [4, 0], [4, 3], [0, 3], [2, 4], [1, 1]]}'
     done >"$work/load-$1-$c.txt") &
    clients+=($!)
  done
  wait "${clients[@]}"  # not nginx, which runs in the background too
}
# Every answer 200, every replica (addresses) served requests, the worst latency with one killed
# within 250 ms of the worst before; prints the figures. Arguments: what, access log, addresses.
check_failover() {
  local what="$1" access_log="$2"
  shift 2
  echo "$what:"
  python3 - "$work" "$access_log" "${@}" <<'PY'
import glob, re, sys
def read(phase):
    rows = [line.split() for f in glob.glob(f"{sys.argv[1]}/load-{phase}-*.txt") for line in open(f)]
    return [r[0] for r in rows], sorted(float(r[1]) * 1000 for r in rows)
codes_before, before = read("before")
codes, during = read("during")
bad = [c for c in codes_before + codes if c != "200"]
print(f"before the kill: {len(before)} answers, median {before[len(before) // 2]:.1f} ms, worst {before[-1]:.1f} ms")
print(f"with a replica killed: {len(during)} answers, median {during[len(during) // 2]:.1f} ms, worst {during[-1]:.1f} ms"
      f" ({during[-1] - before[-1]:+.1f} ms)")
if bad or not before or not during:
    sys.exit(f"container test FAILED: {len(bad)} answers were not 200 ({sorted(set(bad))})")
# Every replica, the killed one (the second) included, served requests: the kill did hit traffic.
served = set(re.findall(r"upstream=([0-9.]+):8080", open(sys.argv[2]).read()))
print(f"replicas that answered: {len(served & set(sys.argv[3:]))} of 3")
if set(sys.argv[3:]) - served:
    sys.exit(f"container test FAILED: replicas {sorted(set(sys.argv[3:]) - served)} answered nothing")
if during[-1] > before[-1] + 250:
    sys.exit("container test FAILED: the worst latency with a replica killed is 250 ms or more above the worst before")
PY
  retried=$(grep -c 'upstream_status=[0-9]*, ' "$access_log" || true)
  echo "requests nginx retried on another replica: $retried"
}

# The load of both phases; `container` is SIGKILLed 1.5 s into the second.
load_with_kill() {
  rm -f "$work"/load-*.txt
  load before 4
  load during 6 &
  local during=$!
  sleep 1.5
  podman kill "$1" >/dev/null 2>>"$work/podman.log"
  wait "$during"
}

load_with_kill "$run_id-replica-2"
check_failover docker/nginx.conf "$work/nginx-access.log" "${addresses[@]}"

if command -v podman-compose >/dev/null; then
  step "docker/compose.yaml with podman-compose, one replica killed under load"
  # No registry: a local stand-in for the nginx image, Debian's nginx with the official image's user.
  if ! podman image exists connect2d-test-nginx; then
    mkdir -p "$work/nginx-image"
    cat >"$work/nginx-image/Containerfile" <<'NGINX'
FROM debian:12-slim
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends nginx-light \
 && rm -rf /var/lib/apt/lists/* && useradd --system --no-create-home --shell /usr/sbin/nologin nginx
STOPSIGNAL SIGQUIT
CMD ["nginx", "-g", "daemon off;"]
NGINX
    podman build --pull=never -q -t connect2d-test-nginx "$work/nginx-image" >>"$work/build.log" 2>&1 ||
      { tail -n 20 "$work/build.log" >&2; fail "the nginx image"; }
  fi
  # docker/compose.yaml with that image and a free host port.
  compose_port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  mkdir -p "$work/compose"
  cp docker/nginx.conf "$work/compose/nginx.conf"
  sed -e 's|image: nginx:.*|image: localhost/connect2d-test-nginx|' -e "s|\"8080:80\"|\"127.0.0.1:$compose_port:80\"|" \
      docker/compose.yaml >"$work/compose/compose.yaml"
  compose=(podman-compose -p "$run_id" -f "$work/compose/compose.yaml")
  "${compose[@]}" up -d --no-build >"$work/compose.log" 2>&1 || { tail -n 20 "$work/compose.log" >&2; fail "podman-compose up"; }
  compose_down() {
    "${compose[@]}" down -t 30 >>"$work/compose.log" 2>&1 || true
    podman network rm -f "${run_id}_default" >/dev/null 2>&1 || true
  }
  trap 'compose_down; cleanup' EXIT
  nginx_port=$compose_port
  wait_healthy "http://127.0.0.1:$compose_port" || { tail -n 20 "$work/compose.log" >&2; fail "compose: no answer through nginx"; }
  addresses=()
  for i in 1 2 3; do
    podman healthcheck run "${run_id}_connect2d_$i" >/dev/null 2>&1 || fail "compose: replica $i's health check"
    addresses+=("$(podman inspect -f "{{(index .NetworkSettings.Networks \"${run_id}_default\").IPAddress}}" "${run_id}_connect2d_$i")")
  done
  podman healthcheck run "${run_id}_proxy_1" >/dev/null 2>&1 || fail "compose: the proxy's health check"
  [ "$(podman inspect -f '{{.HostConfig.ReadonlyRootfs}}' "${run_id}_connect2d_1")" = true ] || fail "compose: read_only"
  load_with_kill "${run_id}_connect2d_2"
  podman logs "${run_id}_proxy_1" 2>/dev/null | grep ' upstream=' >"$work/compose-access.log" || true
  check_failover docker/compose.yaml "$work/compose-access.log" "${addresses[@]}"
  "${compose[@]}" stop -t 30 >>"$work/compose.log" 2>&1 || fail "podman-compose stop -t 30"
  for i in 1 3; do
    status=$(podman inspect -f '{{.State.ExitCode}}' "${run_id}_connect2d_$i")
    [ "$status" = 0 ] || fail "compose: replica $i exited with status $status on podman-compose stop -t 30"
  done
  echo "podman-compose stop -t 30: the replicas left exited 0"
  compose_down
else
  echo "podman-compose is not installed: docker/compose.yaml was not run"
fi
echo "== container test passed ($(date -u +%H:%M:%S))"

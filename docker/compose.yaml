# Three connect2d-server replicas behind nginx, on http://localhost:8080:
#
#   docker compose -f docker/compose.yaml up --build
#   curl -s localhost:8080/v1/reconstruct -H 'Content-Type: application/json' \
#        -d '{"points": [[0, 0], [1, 0], [1, 1], [0, 1]]}'
#
# The replicas are not published: only nginx is reachable from outside. nginx retries a request on
# another replica when one fails (docker/nginx.conf), so a replica can die or be restarted
# without a request failing.
#
# Debian 12's podman-compose (1.0.3) runs this file too (scripts/container-test.sh does), with
# two differences: it ignores stop_grace_period, and its `down` stops after 1 s, which cuts off
# requests that the replicas are still draining, so stop with the grace period given:
#
#   podman-compose -f docker/compose.yaml down -t 30      (or stop -t 30)
#
# The health checks are written as one command line (run by /bin/sh -c, which both images have)
# rather than as ["CMD", ...] lists: podman-compose 1.0.3 edits a list in place for the first
# replica, so that the second fails ("unknown healthcheck test type"), and joins its words so that
# /bin/sh rather than bash reads the proxy's redirection.
name: connect2d

services:
  connect2d:
    image: connect2d:0.1.0
    build:
      context: ..
      dockerfile: docker/Dockerfile
    # The image's settings (CONNECT2D_HOST=0.0.0.0, CONNECT2D_PORT=8080, JSON logs, a 10 s drain)
    # apply; these size each replica to its CPU limit.
    environment:
      CONNECT2D_THREADS: "2"
      CONNECT2D_QUEUE: "64"
      CONNECT2D_DRAIN_TIMEOUT: "10"
    expose:
      - "8080"
    deploy:
      replicas: 3
      resources:
        limits:
          cpus: "2"
          memory: 1g
    # Above the drain timeout: requests in flight finish before Docker sends SIGKILL.
    stop_grace_period: 30s
    restart: unless-stopped
    read_only: true
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    healthcheck:
      test: connect2d health --server http://127.0.0.1:8080 --timeout 2
      interval: 10s
      timeout: 3s
      start_period: 5s
      retries: 3

  proxy:
    image: nginx:1.26-bookworm
    depends_on:
      connect2d:
        condition: service_healthy
    ports:
      - "8080:80"
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    stop_grace_period: 30s
    restart: unless-stopped
    # The nginx image has no HTTP client; bash (essential in Debian) can speak HTTP/1.0 itself.
    healthcheck:
      test: >-
        bash -c 'exec 3<>/dev/tcp/127.0.0.1/80 && printf "GET /nginx-health HTTP/1.0\r\n\r\n" >&3 &&
        head -n 1 <&3 | grep -q " 200 "'
      interval: 10s
      timeout: 3s
      retries: 3

# connect2d-server and the connect2d command line in a slim Debian 12 image (the last stage,
# "runtime", 132 MB), and the video command in an image of its own (the stage "video", 476 MB, with
# FFmpeg and GStreamer):
#
#   docker build -f docker/Dockerfile -t connect2d:0.1.0 .
#   docker run --rm -p 8080:8080 connect2d:0.1.0
#   docker build -f docker/Dockerfile --target video -t connect2d-video:0.1.0 .
#
# The build stage runs the same scripts as continuous integration, so the image is built by exactly
# the steps the test suite checks; tests/deploy also checks this file (stages, user, health check,
# environment) and the runtime package list against the installed binaries.

FROM debian:12 AS build
WORKDIR /src
# The packages first, in their own layer: it is rebuilt only when the package list changes.
COPY scripts/setup.sh scripts/setup.sh
RUN scripts/setup.sh
COPY . .
# Only the installed programs are built (the image needs no test binaries), and the video program
# is kept apart: only the video image has the libraries it links.
RUN scripts/build.sh release connect2d-server connect2d connect2d-video \
 && scripts/install.sh /opt/connect2d build/release \
 && mkdir -p /opt/connect2d-video/bin \
 && mv /opt/connect2d/bin/connect2d-video /opt/connect2d-video/bin/

# `connect2d video` for batch jobs (docker/k8s/video-job.yaml): the runtime image's packages and
# programs, the video program and its libraries.
FROM debian:12-slim AS video
COPY docker/runtime-packages.txt docker/video-packages.txt /tmp/
COPY docker/no-gl-driver /tmp/no-gl-driver
RUN dpkg-deb --build /tmp/no-gl-driver /tmp/no-gl-driver.deb >/dev/null && dpkg -i /tmp/no-gl-driver.deb \
 && apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      $(grep -hv '^#' /tmp/runtime-packages.txt /tmp/video-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/*-packages.txt /tmp/no-gl-driver* \
 && groupadd --system --gid 10001 connect2d \
 && useradd --system --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin connect2d
COPY --from=build /opt/connect2d/ /usr/local/
COPY --from=build /opt/connect2d-video/ /usr/local/
USER 10001:10001
ENTRYPOINT ["connect2d", "video"]

FROM debian:12-slim AS runtime
# Only the shared libraries the programs load, from one list that the tests check; in place of
# Mesa's GLX driver, which libopencv-core's libGLX depends on but never loads here, a stand-in
# package (docker/no-gl-driver).
COPY docker/runtime-packages.txt /tmp/runtime-packages.txt
COPY docker/no-gl-driver /tmp/no-gl-driver
RUN dpkg-deb --build /tmp/no-gl-driver /tmp/no-gl-driver.deb >/dev/null && dpkg -i /tmp/no-gl-driver.deb \
 && apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      $(grep -v '^#' /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt /tmp/no-gl-driver*
COPY --from=build /opt/connect2d/ /usr/local/
# A fixed numeric id, so that Kubernetes can verify runAsNonRoot without resolving a name.
RUN groupadd --system --gid 10001 connect2d \
 && useradd --system --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin connect2d
USER 10001:10001

# Listen on every interface inside the container; JSON logs for the log collector. The drain
# timeout stays well below the grace periods of docker/compose.yaml and docker/k8s (30 s), so that
# requests in flight finish before the orchestrator resorts to SIGKILL.
ENV CONNECT2D_HOST=0.0.0.0 \
    CONNECT2D_PORT=8080 \
    CONNECT2D_LOG_FORMAT=json \
    CONNECT2D_DRAIN_TIMEOUT=10
EXPOSE 8080
# On the port set above: a container run with another CONNECT2D_PORT needs its own --health-cmd.
# connect2d loads no image or video codecs, so each check starts in under 50 ms and 20 MB.
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["connect2d", "health", "--server", "http://127.0.0.1:8080", "--timeout", "2"]
# The daemon stops taking new work on SIGTERM, finishes what is in flight, then exits 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["connect2d-server"]

# Sourced by the container scripts: settings under which Debian 12's podman (as root) builds and
# runs containers on a machine like the test machines, without touching the machine's own
# configuration.
#
# - podman asks the kernel for RLIMIT_NOFILE and RLIMIT_NPROC above what root may raise them to
#   here, and every container then fails to start ("error setting rlimit type 6: operation not
#   permitted"): the defaults are this shell's hard limits, the process limit at most 32768 (the
#   highest that runc could set on the test machines).
# - crun refuses the hybrid cgroup hierarchy these machines have; runc runs.
# - BUILDAH_FORMAT=docker: the OCI image format has no HEALTHCHECK, and podman drops it.

if ! command -v podman >/dev/null 2>&1; then
  echo "podman is not installed (apt-get install podman runc debootstrap)" >&2
  return 77 2>/dev/null || exit 77
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "the container scripts need root (podman with the machine's storage and networks)" >&2
  return 77 2>/dev/null || exit 77
fi

podman_state="${CONNECT2D_CONTAINER_STATE:-/var/tmp/connect2d-container}"
podman_nproc=$(ulimit -Hu)
{ [ "$podman_nproc" = unlimited ] || [ "$podman_nproc" -gt 32768 ]; } && podman_nproc=32768
mkdir -p "$podman_state"
cat > "$podman_state/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=$(ulimit -Hn):$(ulimit -Hn)", "nproc=$podman_nproc:$podman_nproc"]

[engine]
runtime = "runc"
CONF
export CONTAINERS_CONF="$podman_state/containers.conf"
export BUILDAH_FORMAT=docker

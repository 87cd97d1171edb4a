#!/usr/bin/env bash
# Makes the base images docker/Dockerfile starts from, debian:12 and debian:12-slim, without any
# registry: a minimal Debian 12 made by debootstrap from the machine's Debian mirror, imported
# into podman's local storage. They are kept there and made again only when missing (or with
# --rebuild), so later runs of scripts/container-test.sh reuse them.
# Usage: scripts/container-base.sh [--rebuild]
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/podman-env.sh
source scripts/podman-env.sh

rebuild=0
[ "${1:-}" = --rebuild ] && rebuild=1
if [ $rebuild -eq 0 ] && podman image exists debian:12 && podman image exists debian:12-slim; then
  echo "base images: debian:12 and debian:12-slim already made ($(podman image inspect -f '{{.Created}}' debian:12))"
  exit 0
fi
command -v debootstrap >/dev/null || { echo "debootstrap is not installed" >&2; exit 77; }

# The first Debian mirror the machine uses, as apt knows it.
mirror=$(apt-get indextargets --format '$(REPO_URI)' 'Created-By: Packages' 2>/dev/null | grep -v security | head -n 1)
mirror="${mirror:-http://deb.debian.org/debian/}"
security="${mirror%/debian/}/debian-security"

work=$(mktemp -d /var/tmp/connect2d-rootfs.XXXXXX)
trap 'rm -rf "$work"' EXIT
root="$work/rootfs"
echo "base images: debootstrap --variant=minbase bookworm from $mirror"
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$work/debootstrap.log" 2>&1 ||
  { tail -n 20 "$work/debootstrap.log" >&2; exit 1; }

# As in Debian's own images: the release, its updates and its security archive; no downloaded
# packages or package lists left in the image (every Dockerfile runs apt-get update first).
cat > "$root/etc/apt/sources.list" <<SOURCES
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
SOURCES
cat > "$root/etc/apt/apt.conf.d/docker-clean" <<'APT'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache ""; Dir::Cache::srcpkgcache "";
APT
clean() {
  rm -rf "$1"/var/cache/apt/archives/*.deb "$1"/var/cache/apt/*.bin "$1"/var/lib/apt/lists/* \
         "$1"/var/log/* "$1"/tmp/* "$1"/debootstrap
}
clean "$root"
tar --numeric-owner -C "$root" -c . | podman import -q --change 'CMD ["bash"]' - debian:12 >/dev/null

# The slim variant, as Debian's debian:12-slim: no documentation but the copyright files, no manual
# pages and no translations, neither now nor in packages installed later.
cat > "$root/etc/dpkg/dpkg.cfg.d/docker" <<'DPKG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
DPKG
find "$root/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete
rm -rf "$root"/usr/share/man/* "$root"/usr/share/groff/* "$root"/usr/share/info/* "$root"/usr/share/lintian/* \
       "$root"/usr/share/linda/*
find "$root/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
tar --numeric-owner -C "$root" -c . | podman import -q --change 'CMD ["bash"]' - debian:12-slim >/dev/null
podman images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep -E '/debian:12(-slim)? '

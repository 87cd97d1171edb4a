#!/usr/bin/env bash
# Installs every Debian 12 package needed to build, run and test connect2d.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev libcgal-dev libgmp-dev libmpfr-dev
  nlohmann-json3-dev libcpp-httplib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  wrk curl
  clang libclang-rt-14-dev llvm
  nginx chromium libyaml-cpp-dev
  python3-shapely
)

# Node.js 20 or later runs the JavaScript client's tests and drives Chromium for the page's tests;
# Debian's nodejs is only installed when the machine has none.
command -v node >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs what vpsim needs from Debian 12's packages, only what is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libglm-dev libopenmesh-dev libeigen3-dev libceres-dev libvtk9-dev
  googletest libgtest-dev libbenchmark-dev liblzma-dev xz-utils
  libyaml-cpp-dev clang libclang-rt-14-dev
  xvfb xauth libosmesa6-dev libx11-dev
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian packages rockdem builds with, when any is missing (Debian 12, root);
# with --tests also those the test suite reads its outputs and runs the Python examples with.
set -euo pipefail
packages=(cmake g++ make pkg-config git libeigen3-dev libbox2d-dev libimgui-dev libosmesa6-dev libstb-dev
          nlohmann-json3-dev doctest-dev libcli11-dev libgif-dev zlib1g-dev fonts-dejavu-core pybind11-dev python3-dev
          python3-numpy libopenmpi-dev openmpi-bin libmicrohttpd-dev libjpeg-dev libnlopt-cxx-dev libsuitesparse-dev)
if [ "${1:-}" = "--tests" ]; then
  packages+=(python3-vtk9 python3-pytest python3-scipy python3-matplotlib chromium)
  # The browser test's Node.js: Debian's, unless a node and npm are already on PATH.
  command -v node >/dev/null || packages+=(nodejs)
  command -v npm >/dev/null || packages+=(npm)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "rockdem: installing Debian packages needs root: apt-get install -y ${missing[*]}" >&2
  exit 1
fi
apt-get update -q
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"

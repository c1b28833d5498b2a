#!/usr/bin/env bash
# Installs the Debian packages rockdem builds with, when any is missing (Debian 12, root);
# with --tests also those the test suite reads its outputs and runs the Python examples,
# notebooks and ParaView with. With --check it installs nothing: it names what is missing and
# fails (pip's build of the package asks so).
set -euo pipefail
check_only=false
if [ "${1:-}" = "--check" ]; then
  check_only=true
  shift
fi
packages=(cmake g++ make pkg-config git libeigen3-dev libbox2d-dev libimgui-dev libosmesa6-dev libstb-dev
          nlohmann-json3-dev doctest-dev libcli11-dev libgif-dev zlib1g-dev fonts-dejavu-core pybind11-dev python3-dev
          python3-numpy libopenmpi-dev openmpi-bin libmicrohttpd-dev libjpeg-dev libnlopt-cxx-dev libsuitesparse-dev)
if [ "${1:-}" = "--tests" ]; then
  # python3-paraview carries VTK's Python modules too (it replaces python3-vtk9, which conflicts).
  packages+=(python3-pytest python3-scipy python3-matplotlib chromium
             python3-nbclient python3-nbconvert python3-nbformat python3-ipykernel python3-pandas
             paraview python3-paraview xvfb xauth python3-venv python3-pip)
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
if $check_only; then
  echo "rockdem needs these Debian packages: ${missing[*]} (as root: apt-get install -y ${missing[*]}, or scripts/install-deps.sh)" >&2
  exit 1
fi
echo "installing: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "rockdem: installing Debian packages needs root: apt-get install -y ${missing[*]}" >&2
  exit 1
fi
apt-get update -q
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"

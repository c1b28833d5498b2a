#!/usr/bin/env bash
# `pip install .` as a user runs it (docs/python.md): into a venv made with
# --system-site-packages and into the user's site (here a folder of the test's, PYTHONUSERBASE),
# each imported without PYTHONPATH from another folder, its presets its own, the program run
# through `python -m rockdem` and the `rockdem` script; and a build lacking a Debian package
# names it. The build is the source tree's build/ when configured for that Python (only what
# changed is rebuilt). Usage: check_pip_install.sh SOURCE OUT
set -euo pipefail
source=$1 out=$2
rm -rf "$out"
mkdir -p "$out"
cd "$out"
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1

# PYTHON imports the installed package from here, whose folder must be under PREFIX.
check_installed() {
  local python=$1 prefix=$2
  "$python" - "$prefix" <<'PY'
import os, subprocess, sys
import rockdem
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(rockdem.__file__).startswith(prefix), f"imported {rockdem.__file__}, not the copy under {prefix}"
assert os.path.realpath(rockdem.preset_dir()).startswith(prefix), rockdem.preset_dir()
peak = rockdem.micromodel(rockdem.load(rockdem.bundled("kimachi-sandstone-micro-traction")))["stress_pa"].max()
assert abs(peak - 3.5e6) < 1, peak
listed = subprocess.run([sys.executable, "-m", "rockdem", "presets"], check=True, capture_output=True, text=True).stdout
assert "kimachi-sandstone-micro-traction" in listed, listed
print(f"{rockdem.__file__}: micromodel peak {peak / 1e6:.3f} MPa; python -m rockdem presets: {len(listed.splitlines())} lines")
PY
}

start=$(date +%s)
/usr/bin/python3 -m venv --system-site-packages venv
venv/bin/pip install -q "$source"
check_installed venv/bin/python "$out/venv"
venv/bin/rockdem --version | head -1
echo "venv: pip install and checks in $(( $(date +%s) - start )) s"

# Debian marks its Python externally managed (PEP 668): --user needs --break-system-packages.
start=$(date +%s)
export PYTHONUSERBASE=$out/user
/usr/bin/python3 -m pip install -q --user --break-system-packages "$source"
check_installed /usr/bin/python3 "$out/user"
"$out/user/bin/rockdem" --version | head -1
echo "user site: pip install and checks in $(( $(date +%s) - start )) s"
unset PYTHONUSERBASE

# dpkg-query as Debian's, but with libeigen3-dev not installed.
mkdir stub
cat > stub/dpkg-query <<'SH'
#!/bin/sh
for package; do :; done
[ "$package" = libeigen3-dev ] && exit 1
exec /usr/bin/dpkg-query "$@"
SH
chmod +x stub/dpkg-query
if PATH=$out/stub:$PATH venv/bin/pip install "$source" > missing.log 2>&1; then
  echo "pip install succeeded without libeigen3-dev" >&2
  exit 1
fi
grep -q "rockdem needs these Debian packages: libeigen3-dev (as root: apt-get install -y libeigen3-dev" missing.log || {
  echo "pip's failure does not name the missing package:" >&2
  cat missing.log >&2
  exit 1
}
echo "without libeigen3-dev: $(grep -o 'rockdem: pip cannot build.*' missing.log)"

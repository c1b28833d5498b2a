#!/usr/bin/env bash
# The longest functions of the C++ sources (issue 40's table): lines from a function's first
# line to its closing brace, as Universal Ctags (Debian universal-ctags) finds them, and how
# many exceed 60, 80 and 100 lines.
# usage: scripts/longest-functions.sh [N] [FOLDER…]   (default 10; sim render workbench python)
set -euo pipefail
cd "$(dirname "$0")/.."
top=${1:-10}
shift || true
folders=("$@")
[ ${#folders[@]} -gt 0 ] || folders=(sim render workbench python)
command -v ctags >/dev/null || { echo "needs Universal Ctags: apt-get install -y universal-ctags"; exit 2; }
ctags -x --kinds-c++=f --fields=+ne --_xformat="%e %n %N %F" -R "${folders[@]}" |
  awk '{print $1 - $2 + 1, $3, $4 ":" $2}' | sort -rn >/tmp/rockdem-functions.$$
head -n "$top" /tmp/rockdem-functions.$$ | awk '{printf "%5d  %-32s %s\n", $1, $2, $3}'
awk '{if ($1 > 60) a++; if ($1 > 80) b++; if ($1 > 100) c++} END {printf "over 60 lines: %d, over 80: %d, over 100: %d\n", a, b, c}' /tmp/rockdem-functions.$$
rm -f /tmp/rockdem-functions.$$

#!/usr/bin/env bash
# ctest: a command run twice (into OUT/first and OUT/second) writes each listed file, and the
# same bytes both times: outputs are reproducible. report.html differs only by wall times.
# Usage: check_same_twice.sh OUT "FILE …" ROCKDEM ARGS…
set -euo pipefail
out=$1 files=$2
shift 2
rm -rf "$out"
for run in first second; do "$@" --out "$out/$run" --quiet >/dev/null; done
for f in $files; do
  for run in first second; do [ -s "$out/$run/$f" ] || { echo "missing $out/$run/$f"; exit 1; }; done
  if [[ $f == *.html || $f == *.json ]]; then
    cmp -s <(grep -v 'wall\|run time' "$out/first/$f") <(grep -v 'wall\|run time' "$out/second/$f") || { echo "$f differs between two runs"; exit 1; }
  else
    cmp -s "$out/first/$f" "$out/second/$f" || { echo "$f differs between two runs"; exit 1; }
  fi
done
echo "the same bytes twice: $files"

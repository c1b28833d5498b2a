#!/usr/bin/env bash
# ctest: several runs started at once with the same --out each take a folder of their own
# (out, out-2, …) and leave their outputs intact there.
# Usage: check_concurrent_runs.sh ROCKDEM PRESET OUT RUNS
set -euo pipefail
rockdem=$1 preset=$2 out=$3 runs=$4
rm -rf "$out" "$out"-* "$out.list"
mkdir -p "$(dirname "$out")"
pids=()
for k in $(seq "$runs"); do
  "$rockdem" run "$preset" --out "$out" --quiet >>"$out.list" 2>/dev/null &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid"; done
folders=$(sort -u "$out.list" | wc -l)
[ "$folders" = "$runs" ] || { echo "$runs runs reported $folders distinct folders:"; cat "$out.list"; exit 1; }
while read -r folder; do
  for f in curve.csv result.json report.html curve.png; do [ -s "$folder/$f" ] || { echo "$folder/$f missing"; exit 1; }; done
  cmp -s "$folder/curve.csv" "$out/curve.csv" || { echo "$folder/curve.csv differs from $out/curve.csv"; exit 1; }
  tail -c 2 "$folder/result.json" | grep -q '}' || { echo "$folder/result.json is cut short"; exit 1; }
done <"$out.list"
echo "$runs runs at once: $runs folders, each complete"

#!/usr/bin/env bash
# ctest: Ctrl-C in the runs after the configurations (here solver.compare's run of the other
# solver). The run stops there, exits 130 and writes the configurations' outputs without the
# comparison (result.json "interrupted") and a checkpoint after the last configuration;
# resumed, it runs the comparison and ends with the result of the run never interrupted.
# Usage: check_interrupt_after_configurations.sh ROCKDEM PRESET OUT [--set path=value …]
set -euo pipefail
rockdem=$1 preset=$2 out=$3
shift 3
rm -rf "$out"
mkdir -p "$out"
"$rockdem" run "$preset" --out "$out/whole" --quiet "$@" >/dev/null 2>&1
"$rockdem" run "$preset" --out "$out/cut" --quiet "$@" >"$out/cut.out" 2>"$out/cut.err" &
pid=$!
# key_final.png is written when configuration 0 ends: the comparison runs next.
for _ in $(seq 1200); do [ -e "$out/cut/key_final.png" ] && break; sleep 0.05; done
sleep 0.2
kill -s INT "$pid"
status=0
wait "$pid" || status=$?
[ "$status" = 130 ] || { echo "exit $status, expected 130"; cat "$out/cut.err"; exit 1; }
grep -q '"interrupted": true' "$out/cut/result.json" || { echo "result.json does not say interrupted"; exit 1; }
if grep -q '"comparison"' "$out/cut/result.json"; then echo "result.json holds a comparison cut short"; exit 1; fi
[ -e "$out/cut/checkpoint.rdck" ] || { echo "no checkpoint"; exit 1; }
"$rockdem" resume "$out/cut" > "$out/resume.out" 2>&1
grep -q "after its configurations" "$out/resume.out" || { echo "resume did not start after the configurations"; cat "$out/resume.out"; exit 1; }
cmp -s "$out/whole/curve.csv" "$out/cut/curve.csv" || { echo "the resumed curve.csv differs"; exit 1; }
cmp -s <(grep -v '"wall_time' "$out/whole/result.json") <(grep -v '"wall_time' "$out/cut/result.json") ||
  { echo "the resumed result.json differs"; diff <(grep -v '"wall_time' "$out/whole/result.json") <(grep -v '"wall_time' "$out/cut/result.json") | head; exit 1; }
[ ! -e "$out/cut/checkpoint.rdck" ] || { echo "a finished run left its checkpoint"; exit 1; }
echo "interrupted in the comparison run: stopped with the configurations' outputs; resumed, the result of the unbroken run"

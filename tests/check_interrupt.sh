#!/usr/bin/env bash
# ctest: Ctrl-C during a run. One SIGINT: the run stops at its next step, exits 130, writes
# every output for what it has (result.json "interrupted", the report says so) and a
# checkpoint; resumed, it ends with the bytes of the run never interrupted. SIGTERM does the
# same. Two SIGINTs: it exits at once, and no half-written (.tmp) file is left.
# Usage: check_interrupt.sh ROCKDEM PRESET OUT [--set path=value …]
set -euo pipefail
rockdem=$1 preset=$2 out=$3
shift 3
rm -rf "$out"
mkdir -p "$out"
"$rockdem" run "$preset" --out "$out/whole" --quiet "$@" >/dev/null 2>&1

# Starts a run and sends it SIGNAL once it has taken some steps; with `again`, sends it again
# every 20 ms for as long as the run lives, so that one lands while the stopped run writes its
# outputs. One second signal after a fixed pause raced with that writing: on a fast host the
# outputs were written within the pause, and the signal found the run's handlers gone.
# Echoes the run's exit code.
running() { local state; state=$(cut -d' ' -f3 "/proc/$1/stat" 2>/dev/null) && [ "$state" != Z ]; }  # not yet exited
interrupt() {  # folder signal [again]
  local folder=$1 signal=$2 again=${3:-}
  "$rockdem" run "$preset" --out "$folder" "${sets[@]}" >"$folder.out" 2>"$folder.err" &
  local pid=$!
  for _ in $(seq 200); do grep -q "step" "$folder.err" 2>/dev/null && break; sleep 0.05; done
  kill -s "$signal" "$pid" 2>/dev/null || true
  if [ -n "$again" ]; then
    for _ in $(seq 500); do
      sleep 0.02
      running "$pid" || break
      kill -s "$signal" "$pid" 2>/dev/null || break
    done
  fi
  local status=0
  wait "$pid" || status=$?
  echo "$status"
}
sets=("$@")
for signal in INT TERM; do
  status=$(interrupt "$out/$signal" "$signal")
  [ "$status" = 130 ] || { echo "SIG$signal: exit $status, expected 130"; cat "$out/$signal.err"; exit 1; }
  grep -q '"interrupted": true' "$out/$signal/result.json" || { echo "SIG$signal: result.json does not say interrupted"; exit 1; }
  grep -q 'Interrupted</b>' "$out/$signal/report.html" || { echo "SIG$signal: the report does not say interrupted"; exit 1; }
  [ -e "$out/$signal/checkpoint.rdck" ] || { echo "SIG$signal: no checkpoint"; exit 1; }
  "$rockdem" resume "$out/$signal" --quiet >/dev/null 2>&1
  cmp -s "$out/whole/curve.csv" "$out/$signal/curve.csv" || { echo "SIG$signal: the resumed curve.csv differs"; exit 1; }
  cmp -s <(grep -v '"wall_time' "$out/whole/result.json") <(grep -v '"wall_time' "$out/$signal/result.json") ||
    { echo "SIG$signal: the resumed result.json differs"; exit 1; }
done
status=$(interrupt "$out/twice" INT again)
[ "$status" = 130 ] || { echo "twice: exit $status, expected 130"; exit 1; }
grep -q "interrupted twice" "$out/twice.err" || { echo "twice: no message"; cat "$out/twice.err"; exit 1; }
if find "$out/twice" -name '*.tmp' | grep -q .; then echo "twice: half-written files left: $(find "$out/twice" -name '*.tmp')"; exit 1; fi
echo "interrupted by SIGINT and SIGTERM, resumed identical; a second SIGINT exits at once leaving no half-written file"

#!/usr/bin/env bash
# Builds rockdem and runs the whole test suite with ctest. With --sanitize the build uses
# AddressSanitizer and UndefinedBehaviorSanitizer and any report fails the run; it leaves out
# the slow tiers (labels physics_slow, cli_slow: longer runs of code the other tests cover).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tests
scripts/build.sh "$@"
build=build
tiers=()
if [ "${1:-}" = "--sanitize" ]; then
  build=build-sanitize
  tiers=(-LE slow)
fi
# The browser test drives Debian's chromium with puppeteer-core from npm (it downloads no browser).
if [ "$build" = build ] && [ ! -d build/node/node_modules/puppeteer-core ]; then
  npm install --silent --no-audit --no-fund --prefix build/node puppeteer-core@26.2.0
fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export LSAN_OPTIONS=suppressions="$(pwd)/tests/lsan.supp":print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "${tiers[@]}"

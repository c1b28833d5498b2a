#!/usr/bin/env bash
# The default job: builds rockdem (installing what is missing) and runs the default preset
# (Kimachi sandstone, Configuration O, traction) and the micromodel presets of the paper's
# four rock tests, printing where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
for preset in kimachi-sandstone-regular-traction akiyoshi-marble-micro-traction akiyoshi-marble-micro-compression \
              kimachi-sandstone-micro-traction tako-sandstone-micro-traction; do
  build/rockdem run "presets/$preset.json" --out "out/$preset"
done
echo
echo "The results (curve.csv, result.json, preset.json) are in the folders printed above, under $(pwd)/out/"

#!/usr/bin/env bash
# The default job: builds rockdem (installing what is missing), runs the default preset
# (Kimachi sandstone, Configuration O, traction) and the micromodel presets of the paper's
# four rock tests, then the whole paper (`rockdem reproduce`, under two minutes on 2 cores), and
# ends by telling where the default preset's report and the reproduction's are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
main=""
for preset in kimachi-sandstone-regular-traction kimachi-sandstone-micro-traction akiyoshi-marble-micro-traction \
              akiyoshi-marble-micro-compression tako-sandstone-micro-traction; do
  # rockdem prints "report: PATH" last (a new suffixed folder if out/<preset> is taken). The
  # summary is echoed from a variable: `tee /dev/stderr` would reopen (and truncate) a log
  # that stderr is redirected to.
  summary=$(build/rockdem run "presets/$preset.json" --out "out/$preset")
  printf '%s\n' "$summary"
  report=$(sed -n 's/^report: //p' <<<"$summary")
  [ -z "$main" ] && main=$report
  echo >&2
done
# Exit status 3: a statement's verdict changed (the report says which); still say where it is.
status=0
summary=$(build/rockdem reproduce --out out/reproduce) || status=$?
printf '%s\n' "$summary"
reproduction=$(sed -n 's/^report: //p' <<<"$summary")
echo
echo "Each run above wrote report.html, curve.csv, result.json, its plots and key frames into its folder."
echo "The default preset's report (Kimachi sandstone, 1250 disks, uniaxial traction): $(pwd)/$main"
echo "The paper reproduced, every experiment and statement: $(pwd)/$reproduction"
exit $status

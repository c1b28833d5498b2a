#!/usr/bin/env bash
# Rewrites the golden images and curves of the snapshot tests (tests/golden/) from the
# current build, after an intended change to a picture or a curve. Look at the new PNGs
# before committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ROCKDEM_UPDATE_GOLDEN=1 build/tests/rockdem_tests -tc='snapshot*'
git status --short tests/golden

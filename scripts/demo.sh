#!/usr/bin/env bash
# The main job on the embedded default: install what is missing, build, and run the pipeline on wingrock's
# own coarse CFD campaign of the 80-degree delta wing (the committed store
# datasets/campaigns/delta80-coarse-euler/campaign.h5, examples/pipeline/delta80-coarse-euler.toml):
# derivatives, the lag model identified with its covariance, the bifurcation diagram with uncertainty, ROM
# free-to-roll predictions and basins, the cross-check against the campaign's coupled CFD releases, and the
# HTML report results/delta80-coarse-euler/report.html. It reads the store and runs no CFD (about a minute).
#
#   scripts/demo.sh --cfd    runs the CFD campaign as well (examples/campaigns/delta80-coarse-euler/
#                            campaign.toml into results/delta80-coarse-euler/stages/campaign/: ~10 h on one
#                            core, resumable; `mpirun -np N build/bin/wingrock run ...` spreads it over ranks)
#
# Other arguments go to `wingrock run` (--quiet, --force, --json FILE).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
args=()
for a in "$@"; do
  if [[ "$a" == "--cfd" ]]; then
    args+=(--campaign "$root/examples/campaigns/delta80-coarse-euler/campaign.toml")
  else
    args+=("$a")
  fi
done
"$root/scripts/build.sh"
build=${WINGROCK_BUILD_DIR:-$root/build}
"$build/bin/wingrock" run "$root/examples/pipeline/delta80-coarse-euler.toml" "${args[@]}"

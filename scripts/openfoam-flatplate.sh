#!/usr/bin/env bash
# OpenFOAM rhoSimpleFoam on the TMR 2-D zero-pressure-gradient flat plate, on wingrock's own grid, for the
# time-to-solution comparison (docs/verification/fullorder.md, "OpenFOAM rhoSimpleFoam on the TMR flat
# plate"). M 0.2, Re 5e6 per m, T 300 K, Spalart-Allmaras, second-order (linearUpwind) convection.
#
#   scripts/openfoam-flatplate.sh [--build DIR] [--level 137x97] [--case DIR] [--window 5] [--tol 1e-4] [--sample 100]
# (--sample N: wallShearStress every N iterations instead of 100; the stopping window stays 500
# iterations. For a finer Cf history, e.g. the time-to-Cf comparison; the extra output costs CPU time.)
#
# Steps: export the grid (build/bin/export_openfoam_mesh, fullorder/tmr_flat_plate_mesh.hpp) into a fresh
# case made of scripts/openfoam/flatplate/{0,constant,system}; checkMesh; rhoSimpleFoam (serial) with
# wallShearStress written every 100 iterations; scripts/openfoam/flatplate_cf.py follows the run and stops
# it once Cf(x = 0.97) has varied by less than tol (relative) over the last `window` checks (500
# iterations by default), or the run ends on its own (all initial residuals < 1e-8, or endTime).
# Output: one summary line; CASE/cf.csv (x_m, cf along the plate, at the converged iteration),
# CASE/cf_history.csv (iteration, Cf(0.97)), the logs in CASE.
# Needs OpenFOAM (Debian package openfoam; scripts/setup-comparison.sh installs it) and a wingrock build.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
build="$root/build"
level="137x97"
case_dir=""
window=5
tol=1e-4
sample=100
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --level) level="$2"; shift 2 ;;
    --case) case_dir="$2"; shift 2 ;;
    --window) window="$2"; shift 2 ;;
    --tol) tol="$2"; shift 2 ;;
    --sample) sample="$2"; shift 2 ;;
    *) echo "openfoam-flatplate: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
[ -n "$case_dir" ] || case_dir="$build/openfoam-flatplate-$level"
exporter="$build/bin/export_openfoam_mesh"
if [ ! -x "$exporter" ]; then
  echo "openfoam-flatplate: $exporter not found; build it: ninja -C $build export_openfoam_mesh" >&2
  exit 1
fi
bashrc=/usr/share/openfoam/etc/bashrc
if [ ! -f "$bashrc" ]; then
  echo "openfoam-flatplate: OpenFOAM not installed ($bashrc missing); run scripts/setup-comparison.sh" >&2
  exit 1
fi
set +eu
# shellcheck disable=SC1090
source "$bashrc" >/dev/null 2>&1
set -eu
command -v rhoSimpleFoam >/dev/null || { echo "openfoam-flatplate: rhoSimpleFoam not on PATH after $bashrc" >&2; exit 1; }

rm -rf "$case_dir"
mkdir -p "$case_dir"
cp -r "$here/openfoam/flatplate/0" "$here/openfoam/flatplate/constant" "$here/openfoam/flatplate/system" "$case_dir/"
"$exporter" "$case_dir" "$level" > "$case_dir/log.export"
cd "$case_dir"
if [ "$sample" != 100 ]; then
  sed -i "s/^\( *writeInterval *\)100;/\1$sample;/" system/controlDict
  grep -q "writeInterval *$sample;" system/controlDict || { echo "openfoam-flatplate: could not set the sample interval" >&2; exit 1; }
  window=$(( window * 100 / sample ))
fi
checkMesh > log.checkMesh 2>&1 || { echo "openfoam-flatplate: checkMesh failed, see $case_dir/log.checkMesh" >&2; exit 1; }
# The boundary-layer cells have aspect ratios of 10^4 by design; every other check must pass.
failed=$(grep -c '^ \*\*\*' log.checkMesh || true)
if [ "$failed" != "$(grep -c '^ \*\*\*High aspect ratio' log.checkMesh || true)" ]; then
  echo "openfoam-flatplate: checkMesh reports failures other than aspect ratio, see $case_dir/log.checkMesh" >&2
  exit 1
fi
cells=$(sed -n 's/^ *cells: *\([0-9]*\).*/\1/p' log.checkMesh | head -1)
postProcess -func writeCellCentres -time 0 > log.writeCellCentres 2>&1

start=$(date +%s.%N)
rhoSimpleFoam > log.rhoSimpleFoam 2>&1 &
pid=$!
result=$(python3 "$here/openfoam/flatplate_cf.py" monitor "$case_dir" log.rhoSimpleFoam "$pid" --window "$window" --tol "$tol")
wait "$pid" || { echo "openfoam-flatplate: rhoSimpleFoam failed, see $case_dir/log.rhoSimpleFoam" >&2; exit 1; }
end=$(date +%s.%N)
read -r how iteration cf exec_s clock_s <<< "$result"
python3 "$here/openfoam/flatplate_cf.py" cf "$case_dir" "$iteration" --csv cf.csv > /dev/null
last=$(grep '^Time = ' log.rhoSimpleFoam | tail -1 | sed 's/Time = //')
awk -v how="$how" -v it="$iteration" -v last="$last" -v cf="$cf" -v ex="$exec_s" -v cl="$clock_s" \
    -v total="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" -v level="$level" -v cells="$cells" 'BEGIN {
  printf "openfoam-flatplate: %s cells %d: %s at iteration %d (ran to %d), Cf(0.97) = %.6f (TMR 0.002706, %+.2f%%), " \
         "time to that iteration %.1f s CPU / %.0f s wall (run total %.1f s wall)\n",
         level, cells, how, it, last, cf, 100 * (cf / 0.002706 - 1), ex, cl, total }'

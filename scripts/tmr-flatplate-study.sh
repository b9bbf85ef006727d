#!/usr/bin/env bash
# TMR zero-pressure-gradient flat plate with Spalart-Allmaras: grid study and Cf(x) plot.
#   scripts/tmr-flatplate-study.sh [levels]     levels: comma-separated, default 35x25,69x49,137x97
# Builds fullorder_sa_flat_plate_test in $WINGROCK_BUILD_DIR (default build-sa), runs its DISABLED_Study
# (prints the markdown table of docs/verification/fullorder.md, section "Spalart-Allmaras: TMR flat
# plate"), writes the Cf(x) of every level to $out/tmr_flatplate_cf.csv and plots it against the TMR value
# to docs/verification/figures/tmr_flatplate_sa_cf.png. Threads: OMP_NUM_THREADS (default 1).
#
#   scripts/tmr-flatplate-study.sh --compare [level] [--sequence N]     level default 137x97
# (--sequence N: wingrock starts on the coarsest TMR level and solves each coarser level for N iterations
# before it starts the next one from it (grid sequencing); its CPU time counts from the first level.)
# Time to solution against rhoSimpleFoam, both codes in one run on the same machine load: OpenFOAM
# (scripts/openfoam-flatplate.sh, serial: a timing run, and the same run with Cf(0.97) every 10 iterations
# whose Cf history is used with the timing run's clock) then wingrock (Cf(0.97)
# after every iteration, OMP_NUM_THREADS threads, default 2). For each code: the converged Cf(0.97) (its
# last value), and the wall time from which Cf(0.97) stays within 0.1 % of it for the rest of the run
# (same definition for both; OpenFOAM's resolved to 10 iterations), as process CPU time
# (all threads; the fair measure on a loaded machine) and wall time. Writes
# $out/compare_{openfoam,wingrock}_cf_history.csv and prints one line per code.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WINGROCK_BUILD_DIR:-$root/build-sa}
if [ "${1:-}" = "--compare" ]; then
  level=${2:-137x97}
  sequence=""
  [ "${3:-}" = "--sequence" ] && sequence=${4:?--sequence needs the iterations per coarser level}
  wingrock_levels=$level
  if [ -n "$sequence" ]; then
    wingrock_levels=""
    for l in 35x25 69x49 137x97 273x193 545x385; do
      wingrock_levels=${wingrock_levels:+$wingrock_levels,}$l
      [ "$l" = "$level" ] && break
    done
  fi
  out=${WINGROCK_STUDY_DIR:-$build/tmr-flatplate}
  mkdir -p "$out"
  [ -f "$build/build.ninja" ] || cmake -G Ninja -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
  ninja -C "$build" -j2 fullorder_sa_flat_plate_test export_openfoam_mesh
  binary=$(find "$build" -name fullorder_sa_flat_plate_test -type f -perm -u+x | head -n 1)
  echo "compare: machine load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  "$root/scripts/openfoam-flatplate.sh" --build "$build" --level "$level" --case "$out/openfoam-$level" | tee "$out/compare_openfoam.log"
  # The same run again with Cf(0.97) every 10 iterations (its extra output would distort the timing, so the
  # CPU time at each iteration stays the first run's): resolves when Cf enters the 0.1 % band.
  "$root/scripts/openfoam-flatplate.sh" --build "$build" --level "$level" --case "$out/openfoam-$level-sampled" --sample 10 \
    | tee "$out/compare_openfoam_sampled.log"
  # OpenFOAM's Cf history with the solver's wall clock at each sampled iteration.
  /usr/bin/python3 - "$out/openfoam-$level" "$out/compare_openfoam_cf_history.csv" <<'PY'
import re, sys
case, out = sys.argv[1], sys.argv[2]
log = open(f"{case}/log.rhoSimpleFoam").read()
times = {int(m.group(1)): (m.group(2), m.group(3))
         for m in re.finditer(r"\nTime = (\d+)\n.*?ExecutionTime = (\S+) s\s+ClockTime = (\S+) s", log, re.S)}
# Cf from the sampled run (every 10 iterations), the clock from the timing run.
rows = [l.strip().split(",") for l in open(f"{case}-sampled/cf_history.csv").read().split("\n")[1:] if l.strip()]
with open(out, "w") as f:
    f.write("iteration,seconds,cpu_seconds,cf097\n")
    for it, cf in rows:
        cpu, wall = times.get(int(float(it)), ("nan", "nan"))
        f.write(f"{it},{wall},{cpu},{cf}\n")
PY
  rm -f "$out/compare_wingrock_raw.csv"
  echo "compare: machine load before wingrock: $(cut -d' ' -f1-3 /proc/loadavg)"
  env OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}" WINGROCK_SA_LEVELS="$wingrock_levels" WINGROCK_SA_CF_HISTORY="$out/compare_wingrock_raw.csv" \
    ${sequence:+WINGROCK_SA_SEQUENCE=$sequence} \
    "$binary" --gtest_filter='SaFlatPlate.DISABLED_Study' --gtest_also_run_disabled_tests | tee "$out/compare_wingrock.log"
  { echo "iteration,seconds,cpu_seconds,cf097,drop,turbulence_drop"; cut -d, -f2- "$out/compare_wingrock_raw.csv"; } \
    > "$out/compare_wingrock_cf_history.csv"
  /usr/bin/python3 - "$out" <<'PY'
import csv, sys
out = sys.argv[1]
for code in ("openfoam", "wingrock"):
    rows = [r for r in csv.DictReader(open(f"{out}/compare_{code}_cf_history.csv"))]
    t = [float(r["seconds"]) for r in rows]
    cpu = [float(r["cpu_seconds"]) for r in rows]
    cf = [float(r["cf097"]) for r in rows]
    final = cf[-1]
    k = len(cf) - 1
    while k > 0 and abs(cf[k - 1] - final) <= 1e-3 * abs(final):
        k -= 1
    print(f"compare: {code:8s} Cf(0.97) converged {final:.6f} ({100 * (final / 0.002706 - 1):+.2f} % of TMR 0.002706); "
          f"within 0.1 % from iteration {rows[k]['iteration']} at {cpu[k]:.1f} s CPU ({t[k]:.1f} s wall); "
          f"run {rows[-1]['iteration']} iterations, {cpu[-1]:.1f} s CPU ({t[-1]:.1f} s wall)")
PY
  exit 0
fi
levels=${1:-35x25,69x49,137x97}
out=${WINGROCK_STUDY_DIR:-$build/tmr-flatplate}
mkdir -p "$out"
[ -f "$build/build.ninja" ] || cmake -G Ninja -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
ninja -C "$build" -j2 fullorder_sa_flat_plate_test
binary=$(find "$build" -name fullorder_sa_flat_plate_test -type f -perm -u+x | head -n 1)
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} WINGROCK_SA_LEVELS="$levels" WINGROCK_SA_CF_CSV="$out/tmr_flatplate_cf.csv" \
  WINGROCK_VERBOSE=${WINGROCK_VERBOSE:-} "$binary" --gtest_filter='SaFlatPlate.DISABLED_Study' \
  --gtest_also_run_disabled_tests | tee "$out/study.log"
/usr/bin/python3 "$root/scripts/plots/tmr_flatplate_cf.py" "$out/tmr_flatplate_cf.csv" \
  "$root/docs/verification/figures/tmr_flatplate_sa_cf.png"

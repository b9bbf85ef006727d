#!/usr/bin/env bash
# OpenFOAM reference for the prescribed roll oscillation of the 80-deg delta wing (issue 5, "Against
# OpenFOAM's overset solver"): the same meshes as wingrock, the same motion, Cl(t) and the cost per cycle.
# Results and the commands that produced them: docs/verification/openfoam-overset.md.
#
#   scripts/openfoam-overset-roll.sh [--build DIR] [--case DIR] [--mode overset|whole] [--level coarse]
#       [--steps-per-cycle 100] [--cycles 2] [--steps N] [--procs 1] [--outer 3] [--relax 0.3,0.7] [--ddt backward]
#       [--method inverseDistance] [--extent UP,DOWN,LAT,VERT] [--background "EXPORTER ARGS"]
#       [--search-box "X0 Y0 Z0) (X1 Y1 Z1"] [--move-steps 10] [--startup 20] [--incompressible]
#       [--wall-limit SECONDS] [--init-from-incompressible STEPS] [--energy e|h]
#       [--prepare-only]
#
# Case (agreed with the wingrock unsteady example examples/fullorder/delta80-forced-roll-openfoam-match,
# whose meshes are the defaults of --extent and --background, passed to export_overset_roll_meshes):
# seed 002's 80-deg delta wing, sharp edges, coarse level; Euler (mu = 0); M = 0.2, p = 101325 Pa,
# T = 288.15 K (V = 68.06 m/s); alpha = 20 deg (mesh at zero incidence, free stream V (cos a, 0, sin a));
# roll about the mesh x axis (the centreline through the apex) phi(t) = 5 deg sin(2 pi f t),
# f = 1 Hz * V / (25 m/s) = 2.722 Hz (seed 002's reduced frequency); --steps-per-cycle steps per cycle,
# --cycles cycles (costs and the Fourier coefficients are those of the last one); --steps N stops after N
# steps (a sanity run, or a cycle too long to run whole: the per-step cost is then what is reported).
# Start-up: with --energy e the impulsive start from the uniform stream at the full step diverges in the
# first step (negative temperature at the sharp edges; Courant numbers up to ~600 in the thin cells of the
# wing-layer sheet), so the first step is dt / --startup and the step grows by 1.2 per step to dt (~17
# steps for 20);
# --startup 1 starts at dt. The costs are measured over the last --steps-per-cycle steps (at dt).
# --energy e|h: the compressible solver's energy variable, sensible internal energy (e) or sensible
# enthalpy (h, the default). With e, overRhoPimpleDyMFoam diverges on this case whenever the wing rolls at the
# full step: in the first step (negative temperature; from the uniform stream and from an incompressible
# solution alike), or, after a start-up ramp, ~50 steps later (19 of them at dt) at the apex. With h it runs
# (a cycle from the incompressible solution; 10 steps from the uniform stream at dt, --startup 1; see
# docs/verification/openfoam-overset.md, "The compressible run"): hence the default h.
# --init-from-incompressible STEPS (compressible only): first run the incompressible solver
# (overPimpleDyMFoam, or pimpleFoam for --mode whole) on a copy of the case (CASE/init) for STEPS steps,
# the wing at rest (roll amplitude 0), from dt/20 growing by 1.2 per step to dt; then start the compressible
# run from its last step (postprocess.py init-compressible: U; p = p_inf + rho_inf p_k; T isentropic from p;
# the mass flux rho_inf phi and rhoUf = rho_inf Uf from the incompressible fluxes) at t = 0 with the motion
# on. The compressible run then needs no ramp: add --startup 1.
#
# Modes:
#   overset  the near-body grid (delta_wing_mesh.hpp, small outer extent, patch "overset") rolls inside a
#            fixed Cartesian background (background_mesh.hpp): both exported by build/bin/
#            export_overset_roll_meshes, topoSet gives each its cell zone, mergeMeshes joins them, setFields
#            writes zoneID; dynamicOversetFvMesh + multiSolidBodyMotionSolver (oscillatingRotatingMotion),
#            overRhoPimpleDyMFoam, overset stencil --method (inverseDistance or cellVolumeWeight).
#   whole    the delta80 sharp grid with the preset's large extent rolls rigidly (dynamicMotionSolverFvMesh,
#            the same motion function on a zone of all cells), rhoPimpleFoam.
# Both: PIMPLE with --outer outer correctors (the ones before the last under-relaxed by --relax P,UE: p
# by P, the U and energy equations by UE), 2 pressure correctors, linearUpwind, --ddt (backward = BDF2).
#
# Output in CASE (default build-openfoam/openfoam-roll-<mode>): cl.csv (time_s, phi_deg, Cl),
# summary.json (cells, costs per step and per cycle, us per cell per step, overset cell counts, the
# fraction of the step spent in the motion + overset stencil update, measured by moveDynamicMesh on the
# same case for --move-steps steps, Cl at phi = 0, the last cycle's first harmonic), the logs.
# Runs under nice -n 10. Needs OpenFOAM v1912 (Debian package openfoam; scripts/setup-comparison.sh) and
#   ninja -C build-openfoam export_overset_roll_meshes
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
templates="$here/openfoam-overset-roll"
build="$root/build-openfoam"
case_dir=""
mode=overset
level=coarse
steps_per_cycle=100
cycles=2
steps=""
procs=1
n_outer=3
relax_p=0.3
relax_ue=0.7
ddt=backward
method=inverseDistance
# The agreed meshes (examples/fullorder/delta80-forced-roll-openfoam-match/case.toml): near-body extent
# 1 c around, 4 c downstream; background 14 x 8 x 8 m, refinement box at 0.12 m, stretching 1.2.
extent="1,4,1,1"
background="--bg-lower -4,-4,-4 --bg-upper 10,4,4 --bg-box-lower -1.3,-1.6,-1.6 --bg-box-upper 5.8,1.6,1.6 --bg-spacing 0.12 --bg-stretching 1.2"
search_box="-1.4 -1.7 -1.7) (5.9 1.7 1.7"
search_divisions="300 140 140"
move_steps=10
prepare_only=0
startup=20
incompressible=0
wall_limit=0
init_steps=0
energy=h
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --case) case_dir="$2"; shift 2 ;;
    --mode) mode="$2"; shift 2 ;;
    --level) level="$2"; shift 2 ;;
    --steps-per-cycle) steps_per_cycle="$2"; shift 2 ;;
    --cycles) cycles="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --procs) procs="$2"; shift 2 ;;
    --outer) n_outer="$2"; shift 2 ;;
    --relax) relax_p="${2%,*}"; relax_ue="${2#*,}"; shift 2 ;;
    --ddt) ddt="$2"; shift 2 ;;
    --method) method="$2"; shift 2 ;;
    --extent) extent="$2"; shift 2 ;;
    --background) background="$2"; shift 2 ;;
    --search-box) search_box="$2"; shift 2 ;;
    --move-steps) move_steps="$2"; shift 2 ;;
    --prepare-only) prepare_only=1; shift ;;
    --startup) startup="$2"; shift 2 ;;
    --incompressible) incompressible=1; shift ;;
    --wall-limit) wall_limit="$2"; shift 2 ;;
    --init-from-incompressible) init_steps="$2"; shift 2 ;;
    --energy) energy="$2"; shift 2 ;;
    *) echo "openfoam-overset-roll: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
case "$mode" in overset|whole) ;; *) echo "openfoam-overset-roll: --mode: expected overset or whole, got '$mode'" >&2; exit 2 ;; esac
case "$energy" in
  e) energy_name=sensibleInternalEnergy ;;
  h) energy_name=sensibleEnthalpy ;;
  *) echo "openfoam-overset-roll: --energy: expected e or h, got '$energy'" >&2; exit 2 ;;
esac
[ -n "$case_dir" ] || case_dir="$build/openfoam-roll-$mode"
exporter="$build/bin/export_overset_roll_meshes"
if [ ! -x "$exporter" ]; then
  echo "openfoam-overset-roll: $exporter not found; build it: ninja -C $build export_overset_roll_meshes" >&2
  exit 1
fi
bashrc=/usr/share/openfoam/etc/bashrc
[ -f "$bashrc" ] || bashrc=/usr/lib/openfoam/openfoam1912/etc/bashrc
if [ ! -f "$bashrc" ]; then
  echo "openfoam-overset-roll: OpenFOAM not installed (no etc/bashrc); run scripts/setup-comparison.sh" >&2
  exit 1
fi
set +eu
# shellcheck disable=SC1090
source "$bashrc" >/dev/null 2>&1
set -eu
command -v overRhoPimpleDyMFoam >/dev/null || { echo "openfoam-overset-roll: overRhoPimpleDyMFoam not on PATH after $bashrc" >&2; exit 1; }

# The flow and the motion (wingrock's gas constants: fullorder/gas.hpp).
read -r v_inf ux uz freq omega period dt q area span t_end n_steps <<< "$(python3 - "$steps_per_cycle" "$cycles" "$steps" <<'EOF'
import math, sys
per, cycles, steps = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
gamma, R, T, p, mach, alpha = 1.4, 287.058, 288.15, 101325.0, 0.2, math.radians(20.0)
v = mach * math.sqrt(gamma * R * T)
f = v / 25.0                      # seed 002: 1 Hz at 25 m/s, the same reduced frequency
period = 1.0 / f
dt = period / per
n = int(steps) if steps else per * cycles
q = 0.5 * p / (R * T) * v * v
span, chord = 0.3875, 1.090       # delta80_spec: planform area = span * root chord / 2
print(f"{v:.10g} {v*math.cos(alpha):.10g} {v*math.sin(alpha):.10g} {f:.10g} {2*math.pi*f:.10g} {period:.10g} "
      f"{dt:.10g} {q:.10g} {0.5*span*chord:.10g} {span:.10g} {n*dt:.10g} {n}")
EOF
)"
if [ "$startup" -gt 1 ]; then
  adjust=yes; dt0=$(python3 -c "print($dt / $startup)")
else
  adjust=no; dt0=$dt
fi
echo "openfoam-overset-roll: mode $mode, V = $v_inf m/s, f = $freq Hz, dt = $dt s, $n_steps steps"

rm -rf "$case_dir"
mkdir -p "$case_dir/meshes"
meshes="$case_dir/meshes"

fill() {  # fill TEMPLATE > OUT with this run's values
  sed -e "s/@P_INF@/101325/g" -e "s/@T_INF@/288.15/g" -e "s/@U_INF@/($ux 0 $uz)/g" \
      -e "s/@AMPLITUDE_DEG@/5/g" -e "s/@OMEGA@/$omega/g" -e "s/@END_TIME@/$t_end/g" -e "s/@DELTA_T@/$dt/g" \
      -e "s/@DELTA_T0@/$dt0/g" -e "s/@ADJUST_TIME_STEP@/$adjust/g" \
      -e "s/@WRITE_INTERVAL@/$n_steps/g" -e "s/@DDT_SCHEME@/$ddt/g" -e "s/@OVERSET_METHOD@/$method/g" \
      -e "s/@N_OUTER@/$n_outer/g" -e "s/@RESIDUAL_CONTROL@//g" \
      -e "s/@P_SOLVER@/$p_solver/g" \
      -e "s/@FORCES_RHO@/$forces_rho/g" -e "s/@RHO_INF@/$rho_inf/g" -e "s/@P_REF@/$p_ref/g" -e "s/@RELAX_P@/$relax_p/g" -e "s/@RELAX_UE@/$relax_ue/g" \
      -e "s/@SEARCH_BOX@/$search_box/g" -e "s/@SEARCH_DIVISIONS@/$search_divisions/g" \
      -e "s/@SOLVER@/$solver/g" -e "s/@DYNAMIC_FV_MESH@/$dynamic_mesh/g" -e "s/@MOVING_ZONE@/$moving_zone/g" \
      -e "s/@MINMAX_FIELDS@/$minmax_fields/g" -e "s/@ENERGY@/$energy_name/g" -e "s/@ZONE@/${zone:-none}/g" "$1" > "$2"
}

if [ "$mode" = overset ]; then
  solver=overRhoPimpleDyMFoam; dynamic_mesh=dynamicOversetFvMesh; moving_zone=nearbody
  p_solver="solver PBiCGStab; preconditioner DILU;"
  components=(background nearbody)
  # shellcheck disable=SC2086
  "$exporter" "$meshes" --level "$level" --extent "$extent" $background | tee "$case_dir/log.export"
else
  solver=rhoPimpleFoam; dynamic_mesh=dynamicMotionSolverFvMesh; moving_zone=single
  p_solver="solver GAMG; smoother GaussSeidel;"
  components=(single)
  # shellcheck disable=SC2086
  "$exporter" "$meshes" --level "$level" --extent "$extent" $background --single | tee "$case_dir/log.export"
fi

# the incompressible solver of this mode (the --incompressible run, or the --init-from-incompressible one)
incompressible_solver=${solver/Rho/}; incompressible_solver=${incompressible_solver/rhoPimpleFoam/pimpleFoam}
if [ "$incompressible" = 1 ]; then
  solver=$incompressible_solver
  forces_rho=rhoInf; p_ref=0; minmax_fields="p U"
  if [ "$init_steps" -gt 0 ]; then
    echo "openfoam-overset-roll: --init-from-incompressible is for the compressible run only" >&2; exit 2
  fi
else
  forces_rho=rho; p_ref=101325; minmax_fields="p T U"
fi
rho_inf=$(python3 -c "print(101325 / (287.058 * 288.15))")

# Each component: system files, its cell zone (topoSet); the near-body grid's outer patch becomes "overset".
for zone in "${components[@]}"; do
  mkdir -p "$meshes/$zone/system"
  fill "$templates/system/controlDict" "$meshes/$zone/system/controlDict"
  fill "$templates/system/fvSchemes" "$meshes/$zone/system/fvSchemes"
  fill "$templates/system/fvSolution" "$meshes/$zone/system/fvSolution"
  fill "$templates/system/topoSetDict.template" "$meshes/$zone/system/topoSetDict"
  if [ "$zone" = nearbody ]; then
    python3 - "$meshes/$zone/constant/polyMesh/boundary" <<'EOF'
import re, sys
path = sys.argv[1]
text = open(path).read()
new, n = re.subn(r"(\n\s*)farfield(\s*\{\s*type\s+)patch;", r"\1overset\2overset;\n        inGroups        1(overset);", text)
if n != 1:
    raise SystemExit(f"openfoam-overset-roll: no 'farfield' patch of type patch in {path}")
open(path, "w").write(new)
EOF
  fi
  (cd "$meshes/$zone" && topoSet > log.topoSet 2>&1) || { echo "openfoam-overset-roll: topoSet failed, see $meshes/$zone/log.topoSet" >&2; exit 1; }
done

# The case: the background (or the single grid) with the near-body grid merged in.
cp -r "$meshes/${components[0]}/constant" "$case_dir/"
mkdir -p "$case_dir/system" "$case_dir/0"
zone=""
for f in controlDict fvSchemes fvSolution setFieldsDict; do fill "$templates/system/$f" "$case_dir/system/$f"; done
for f in thermophysicalProperties turbulenceProperties dynamicMeshDict; do fill "$templates/constant/$f" "$case_dir/constant/$f"; done
for f in p U T zoneID; do fill "$templates/0.orig/$f" "$case_dir/0/$f"; done
if [ "$incompressible" = 1 ]; then
  fill "$templates/0.orig/p.incompressible" "$case_dir/0/p"
  fill "$templates/constant/transportProperties" "$case_dir/constant/transportProperties"
  rm -f "$case_dir/0/T" "$case_dir/constant/thermophysicalProperties"
fi
cat > "$case_dir/system/decomposeParDict" <<EOF
FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains $procs;
method          scotch;
EOF
cd "$case_dir"
if [ "$mode" = overset ]; then
  mergeMeshes -overwrite . "$meshes/nearbody" > log.mergeMeshes 2>&1 || { echo "openfoam-overset-roll: mergeMeshes failed, see $case_dir/log.mergeMeshes" >&2; exit 1; }
  setFields > log.setFields 2>&1 || { echo "openfoam-overset-roll: setFields failed, see $case_dir/log.setFields" >&2; exit 1; }
else
  rm -f 0/zoneID system/setFieldsDict
fi
checkMesh > log.checkMesh 2>&1 || { echo "openfoam-overset-roll: checkMesh failed, see $case_dir/log.checkMesh" >&2; exit 1; }
# The thin cells of the near-body grid's wing-layer sheet have aspect ratios ~1e3 by design (the flat plate
# comparison's rule): every other check must pass.
failed=$(grep -c '^ \*\*\*' log.checkMesh || true)
if [ "$failed" != "$(grep -c '^ \*\*\*High aspect ratio' log.checkMesh || true)" ]; then
  echo "openfoam-overset-roll: checkMesh reports failures other than aspect ratio, see $case_dir/log.checkMesh" >&2
  exit 1
fi
cells=$(sed -n 's/^ *cells: *\([0-9]*\).*/\1/p' log.checkMesh | head -1)
echo "openfoam-overset-roll: $cells cells; checkMesh: $(grep -E '^(Mesh OK|Failed)' log.checkMesh | head -1)"
[ "$prepare_only" = 0 ] || exit 0

# --init-from-incompressible: the incompressible solution on the same mesh, wing at rest, as the initial
# fields of the compressible run.
if [ "$init_steps" -gt 0 ]; then
  init="$case_dir/init"
  rm -rf "$init" && mkdir -p "$init"
  cp -r constant system 0 "$init/"
  rm -f "$init/0/T" "$init/constant/thermophysicalProperties"
  saved=("$solver" "$forces_rho" "$p_ref" "$minmax_fields")
  solver=$incompressible_solver; forces_rho=rhoInf; p_ref=0; minmax_fields="p U"
  fill "$templates/system/controlDict" "$init/system/controlDict"
  fill "$templates/0.orig/p.incompressible" "$init/0/p"
  fill "$templates/constant/transportProperties" "$init/constant/transportProperties"
  solver=${saved[0]}; forces_rho=${saved[1]}; p_ref=${saved[2]}; minmax_fields=${saved[3]}
  init_dt0=$(python3 -c "print($dt / 20)")
  # the time the ramp reaches after STEPS steps (OpenFOAM grows the step by 1.2 per step up to dt, the
  # first step included)
  t_init=$(python3 -c "
t, d = 0.0, min(1.2 * $init_dt0, $dt)
for k in range($init_steps):
    t += d; last = d; d = min(1.2 * d, $dt)
print(repr(t + 0.25 * last))")
  sed -i -e "s/^endTime .*/endTime         $t_init;/" -e "s/^writeInterval .*/writeInterval   $init_steps;/" \
         -e "s/^deltaT .*/deltaT          $init_dt0;/" -e "s/^adjustTimeStep .*/adjustTimeStep  yes;/" \
         -e "s/^writeFormat .*/writeFormat     ascii;/" -e "s/^purgeWrite .*/purgeWrite      0;/" "$init/system/controlDict"
  sed -i -e "s/^\( *amplitude *\).*/\1(0 0 0);/" "$init/constant/dynamicMeshDict"
  echo "openfoam-overset-roll: initial fields from $incompressible_solver, $init_steps steps at rest (t = $t_init s), in $init"
  (cd "$init" && nice -n 10 "$incompressible_solver" > log."$incompressible_solver" 2>&1) ||
    { echo "openfoam-overset-roll: $incompressible_solver (--init-from-incompressible) failed, see $init/log.$incompressible_solver" >&2; exit 1; }
  latest=$(cd "$init" && ls -d [0-9]* | grep -v '^0$' | sort -g | tail -1 || true)
  [ -n "$latest" ] || { echo "openfoam-overset-roll: no time written in $init" >&2; exit 1; }
  python3 "$templates/postprocess.py" init-compressible "$init/$latest" 0 --rho-inf "$rho_inf" | tee log.init-compressible
fi

# The cost of one mesh update (rigid motion + overset stencil update; the solver makes one per step) alone,
# by moveDynamicMesh for --move-steps steps: it updates the mesh once per PIMPLE outer iteration and checks
# the mesh every step, so the update costs (run with 1 outer iteration) - (the same on a static mesh, which
# only checks it).
if [ "$move_steps" -gt 0 ]; then
  for run in static 1; do
    rm -rf "$case_dir/move" && mkdir -p "$case_dir/move"
    cp -r constant system 0 "$case_dir/move/"
    sed -i -e "s/^endTime .*/endTime         $(python3 -c "print($dt*$move_steps)");/" \
           -e "s/^writeInterval .*/writeInterval   100000;/" -e "s/^adjustTimeStep .*/adjustTimeStep  no;/" \
           -e "s/^deltaT .*/deltaT          $dt;/" "$case_dir/move/system/controlDict"
    outer=$run
    if [ "$run" = static ]; then
      outer=1
      sed -i -e "s/^dynamicFvMesh .*/dynamicFvMesh       staticFvMesh;/" "$case_dir/move/constant/dynamicMeshDict"
    fi
    sed -i -e "s/^\( *nOuterCorrectors\) .*/\1 $outer;/" "$case_dir/move/system/fvSolution"
    (cd "$case_dir/move" && nice -n 10 moveDynamicMesh -noFunctionObjects > "../log.moveDynamicMesh.$run" 2>&1) ||
      echo "openfoam-overset-roll: moveDynamicMesh failed (see $case_dir/log.moveDynamicMesh.$run); no update cost" >&2
  done
  rm -rf "$case_dir/move"
fi

start=$(date +%s.%N)
# --wall-limit S stops the solver after S seconds (timeout's exit status 124) and post-processes the steps
# it made: the per-step costs are then what the run measured.
limit=()
[ "$wall_limit" = 0 ] || limit=(timeout "$wall_limit")
status=0
if [ "$procs" -gt 1 ]; then
  decomposePar > log.decomposePar 2>&1 || { echo "openfoam-overset-roll: decomposePar failed, see $case_dir/log.decomposePar" >&2; exit 1; }
  "${limit[@]}" nice -n 10 mpirun -np "$procs" --oversubscribe "$solver" -parallel > "log.$solver" 2>&1 || status=$?
else
  "${limit[@]}" nice -n 10 "$solver" > "log.$solver" 2>&1 || status=$?
fi
if [ "$status" = 124 ]; then
  echo "openfoam-overset-roll: $solver stopped after --wall-limit $wall_limit s; post-processing the steps it made"
elif [ "$status" != 0 ]; then
  echo "openfoam-overset-roll: $solver failed (exit $status), see $case_dir/log.$solver" >&2
  exit 1
fi
end=$(date +%s.%N)
python3 "$templates/postprocess.py" summary "$case_dir" --log "log.$solver" --cells "$cells" --period "$period" \
  --steps-per-cycle "$steps_per_cycle" --amplitude-deg 5 --q "$q" --area "$area" --span "$span" \
  --move-logs log.moveDynamicMesh.static,log.moveDynamicMesh.1,log.moveDynamicMesh.3 --csv cl.csv --json summary.json > /dev/null
python3 - summary.json "$mode" "$procs" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
o = s.get("overset", {})
frac = s.get("overset_update_fraction_of_step")
print(f"openfoam-overset-roll: {sys.argv[2]}, {sys.argv[3]} process(es), {s['cells']} cells, {s['time_steps_run']} steps "
      f"({sys.argv[4]} s wall in all); measured over {s['steps_measured']} steps: {s['wall_s_per_step']:.3f} s wall "
      f"({s['cpu_s_per_step']:.3f} s CPU) per step = {s['us_wall_per_cell_per_step']:.1f} us wall per cell per step, "
      f"{s['wall_s_per_cycle']:.0f} s wall per cycle" + (" (full cycle)" if s["full_cycle_measured"] else " (extrapolated)")
      + (f"; motion + overset update {100*frac:.0f} % of a step" if frac else "")
      + (f"; holes {o['min_hole']}..{o['max_hole']}, interpolated {o['min_interpolated']}..{o['max_interpolated']}" if o else ""))
EOF

#!/usr/bin/env python3
"""Post-processing of the OpenFOAM overset roll reference (scripts/openfoam-overset-roll.sh).

  postprocess.py summary CASE --log LOG --cells N --period T --steps-per-cycle N --amplitude-deg A
                 --q Q --area S --span B [--overset-log LOG] [--move-log LOG] --csv OUT.csv --json OUT.json
  postprocess.py plot CSV [CSV ...] --labels A,B --out FIG.png [--cl-ref 0.5765] [--cl-range 0.4,0.7]

summary reads the forces function object's moment file (postProcessing/forces/0/moment.dat, or the
older forces.dat), the solver log (ExecutionTime / ClockTime after every step, the "Overset analysis"
cell counts) and, when given, the logs of moveDynamicMesh on the same case on a static mesh and with 1 and 3 mesh updates
per step (1 update - static = the cost of one update: rigid motion plus the overset stencil update). Rolling moment: body x is mesh -x, so L = -M_x(mesh) and
Cl = L / (q S b) (fullorder/forces.hpp); CL = lift / (q S) is written too (the column after Cl). phi(t) = A sin(2 pi t / T) is the prescribed roll angle. Costs are
those of the last simulated cycle (the first is the start-up transient); the step count of a cycle comes
from the log, so a short run reports per-step costs over whatever steps it made.
"""
import argparse
import glob
import json
import math
import os
import re
import sys


def read_forces(case):
    """(times, total force, total moment) in mesh axes from the forces function object, the last write of
    every time kept (v1912 writes force.dat and moment.dat; older versions one forces.dat)."""
    base = os.path.join(case, "postProcessing", "forces")
    split = sorted(glob.glob(os.path.join(base, "*", "moment.dat")))
    sources = [(split, 1, sorted(glob.glob(os.path.join(base, "*", "force.dat"))), 1)] if split else \
              [(sorted(glob.glob(os.path.join(base, "*", "forces.dat"))), 10, None, 1)]
    moment_files, m_col, force_files, f_col = sources[0]
    if not moment_files:
        raise SystemExit(f"postprocess: no postProcessing/forces/*/moment.dat or forces.dat in {case}")

    def table(files, column):
        rows = {}
        for name in files:
            with open(name) as f:
                for line in f:
                    if line.startswith("#") or not line.strip():
                        continue
                    values = [float(v) for v in re.sub(r"[()]", " ", line).split()]
                    rows[values[0]] = values[column:column + 3]
        return rows

    moments = table(moment_files, m_col)
    forces = table(force_files if force_files else moment_files, f_col)
    times = sorted(moments)
    return times, [forces.get(t, [math.nan] * 3) for t in times], [moments[t] for t in times]


def read_log(path):
    """Per step: time, ExecutionTime, ClockTime; and the overset cell counts of every analysis."""
    steps, counts = [], []
    time = None
    current = {}
    with open(path, errors="replace") as f:
        for line in f:
            m = re.match(r"^Time = ([0-9.eE+-]+)", line)
            if m:
                time = float(m.group(1))
                continue
            m = re.match(r"^ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s", line)
            if m and time is not None:
                steps.append((time, float(m.group(1)), float(m.group(2))))
                continue
            m = re.match(r"^Overset analysis : nCells : (\d+)", line)
            if m:
                current = {"cells": int(m.group(1))}
                continue
            m = re.match(r"^\s*(calculated|interpolated|hole)\s*: (\d+)", line)
            if m and current:
                current[m.group(1)] = int(m.group(2))
                if m.group(1) == "hole":
                    counts.append(current)
                    current = {}
    return steps, counts


def move_cost(path):
    """Seconds of CPU per step of moveDynamicMesh, from its log (None when it made fewer than 3 steps)."""
    if not os.path.exists(path):
        return None
    steps, _ = read_log(path)
    if len(steps) < 3:
        return None
    # the first step includes the set-up (reading the mesh, building the search structures)
    return (steps[-1][1] - steps[0][1]) / (len(steps) - 1)


def summary(a):
    steps, counts = read_log(a.log)
    if len(steps) < 2:
        raise SystemExit(f"postprocess: fewer than 2 time steps in {a.log}")
    times, force, moment = read_forces(a.case)
    alpha = math.radians(a.alpha_deg)
    cl = [-m[0] / (a.q * a.area * a.span) for m in moment]
    # lift along e_L = (-sin a, 0, cos a) of the mesh axes (fullorder/forces.hpp), for the check against
    # the steady CL
    lift = [(-math.sin(alpha) * f[0] + math.cos(alpha) * f[2]) / (a.q * a.area) for f in force]
    with open(a.csv, "w") as out:
        out.write("time_s,phi_deg,Cl,CL\n")
        for t, c, l in zip(times, cl, lift):
            phi = a.amplitude_deg * math.sin(2.0 * math.pi * t / a.period)
            out.write(f"{t:.9g},{phi:.9g},{c:.9g},{l:.9g}\n")

    n = len(steps)
    per_cycle = a.steps_per_cycle
    # the last full cycle if there is one past the first, else every step but the first (start-up)
    if n >= 2 * per_cycle:
        first, last = n - per_cycle - 1, n - 1
    else:
        first, last = 0, n - 1
    counted = last - first
    cpu = steps[last][1] - steps[first][1]
    wall = steps[last][2] - steps[first][2]
    result = {
        "cells": a.cells,
        "time_steps_run": n,
        "simulated_time_s": steps[-1][0],
        "steps_measured": counted,
        "measured_from_time_s": steps[first][0],
        "measured_to_time_s": steps[last][0],
        "cpu_s_per_step": cpu / counted,
        "wall_s_per_step": wall / counted,
        "us_cpu_per_cell_per_step": 1e6 * cpu / counted / a.cells,
        "us_wall_per_cell_per_step": 1e6 * wall / counted / a.cells,
        "cpu_s_per_cycle": cpu / counted * per_cycle,
        "wall_s_per_cycle": wall / counted * per_cycle,
        "full_cycle_measured": counted == per_cycle,
        "total_wall_s": steps[-1][2],
        "total_cpu_s": steps[-1][1],
    }
    if counts:
        result["overset"] = {
            "analyses": len(counts),
            "first": counts[0],
            "last": counts[-1],
            "max_hole": max(c.get("hole", 0) for c in counts),
            "min_hole": min(c.get("hole", 0) for c in counts),
            "max_interpolated": max(c.get("interpolated", 0) for c in counts),
            "min_interpolated": min(c.get("interpolated", 0) for c in counts),
        }
    if a.move_logs:
        static, one, three = (move_cost(os.path.join(a.case, p)) for p in a.move_logs.split(","))
        if static is not None and one is not None:
            c = one - static  # the same mesh check each step; one update per step on the moving mesh
            result["moveDynamicMesh_cpu_s_per_step"] = {"static": static, "1_update": one, "3_updates": three}
            result["overset_update_cpu_s_per_step"] = c
            result["overset_update_fraction_of_step"] = c / result["cpu_s_per_step"]
    # Cl at phi = 0 (t = k T / 2) by linear interpolation, and the first harmonic of the last cycle
    zero = []
    for i in range(1, len(times)):
        k = round(times[i] / (0.5 * a.period))
        tk = k * 0.5 * a.period
        if k > 0 and times[i - 1] < tk <= times[i]:
            w = (tk - times[i - 1]) / (times[i] - times[i - 1])
            zero.append({"time_s": tk, "Cl": cl[i - 1] + w * (cl[i] - cl[i - 1]),
                         "CL": lift[i - 1] + w * (lift[i] - lift[i - 1])})
    result["Cl_at_phi0"] = zero
    t_end = times[-1]
    window = [(t, c) for t, c in zip(times, cl) if t > t_end - a.period * (1 - 1e-9)]
    if len(window) >= per_cycle // 2 and t_end >= a.period * (2 - 1e-6):
        w = 2.0 * math.pi / a.period
        m = len(window)
        cl0 = sum(c for _, c in window) / m
        cls = 2.0 / m * sum(c * math.sin(w * t) for t, c in window)
        clc = 2.0 / m * sum(c * math.cos(w * t) for t, c in window)
        result["last_cycle_fourier"] = {"Cl0": cl0, "Cls": cls, "Clc": clc,
                                        "Cl_min": min(c for _, c in window), "Cl_max": max(c for _, c in window)}
    with open(a.json, "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))


def plot(a):
    """Cl(t) with phi(t), CL(t), and Cl against phi (second half of each run)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = a.labels.split(",") if a.labels else a.csv
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4))
    first = None
    for name, label in zip(a.csv, labels):
        t, phi, cl, lift = [], [], [], []
        with open(name) as f:
            next(f)
            for line in f:
                v = [float(x) for x in line.split(",")]
                t.append(v[0]); phi.append(v[1]); cl.append(v[2]); lift.append(v[3] if len(v) > 3 else math.nan)
        first = first or (t, phi)
        ax1.plot(t, cl, label=label)
        ax2.plot(t, lift, label=label)
        n = len(t)
        ax3.plot(phi[n // 2:], cl[n // 2:], label=label)
    twin = ax1.twinx()
    twin.plot(first[0], first[1], "k:", lw=1)
    twin.set_ylabel("phi [deg] (dotted, first run)")
    ax1.set_xlabel("t [s]"); ax1.set_ylabel("Cl"); ax1.grid(True); ax1.legend(loc="upper left")
    ax2.set_xlabel("t [s]"); ax2.set_ylabel("CL"); ax2.grid(True)
    if a.cl_ref is not None:
        ax2.axhline(a.cl_ref, color="r", ls="--", lw=1, label=f"steady CL {a.cl_ref}")
        ax2.legend()
    if a.cl_range:
        lo, hi = (float(x) for x in a.cl_range.split(","))
        ax2.set_ylim(lo, hi)
    ax3.set_xlabel("phi [deg]"); ax3.set_ylabel("Cl"); ax3.grid(True); ax3.set_title("second half of the run")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("summary")
    s.add_argument("case")
    s.add_argument("--log", required=True)
    s.add_argument("--cells", type=int, required=True)
    s.add_argument("--period", type=float, required=True)
    s.add_argument("--steps-per-cycle", type=int, required=True)
    s.add_argument("--amplitude-deg", type=float, required=True)
    s.add_argument("--q", type=float, required=True)
    s.add_argument("--area", type=float, required=True)
    s.add_argument("--span", type=float, required=True)
    s.add_argument("--alpha-deg", type=float, default=20.0)
    s.add_argument("--move-logs", help="the moveDynamicMesh logs: static, 1 and 3 updates per step, comma-separated")
    s.add_argument("--csv", required=True)
    s.add_argument("--json", required=True)
    g = sub.add_parser("plot")
    g.add_argument("csv", nargs="+")
    g.add_argument("--labels")
    g.add_argument("--out", required=True)
    g.add_argument("--cl-ref", type=float, help="a reference CL drawn as a line (the steady value)")
    g.add_argument("--cl-range", help="LO,HI of the CL axis")
    a = p.parse_args()
    summary(a) if a.command == "summary" else plot(a)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Post-processing of the OpenFOAM overset roll reference (scripts/openfoam-overset-roll.sh).

  postprocess.py summary CASE --log LOG --cells N --period T --steps-per-cycle N --amplitude-deg A
                 --q Q --area S --span B [--overset-log LOG] [--move-log LOG] --csv OUT.csv --json OUT.json
  postprocess.py plot CSV [CSV ...] --labels A,B --out FIG.png [--cl-ref 0.5765] [--cl-range 0.4,0.7]
  postprocess.py init-compressible SRC_TIME_DIR DST_0_DIR --rho-inf RHO [--p-inf 101325] [--t-inf 288.15]
                 [--temperature isentropic|uniform] [--p-floor 0.5] [--u-max 3]

summary reads the forces function object's moment file (postProcessing/forces/0/moment.dat, or the
older forces.dat), the solver log (ExecutionTime / ClockTime after every step, the "Overset analysis"
cell counts) and, when given, the logs of moveDynamicMesh on the same case on a static mesh and with 1 and 3 mesh updates
per step (1 update - static = the cost of one update: rigid motion plus the overset stencil update). Rolling moment: body x is mesh -x, so L = -M_x(mesh) and
Cl = L / (q S b) (fullorder/forces.hpp); CL = lift / (q S) is written too (the column after Cl). phi(t) = A sin(2 pi t / T) is the prescribed roll angle. Costs are
those of the last simulated cycle (the first is the start-up transient); the step count of a cycle comes
from the log, so a short run reports per-step costs over whatever steps it made; the cost of the steps at
the full time step alone (after a start-up ramp) is reported too (*_at_full_dt), and the range of the
fields the fieldMinMax function object logs (postProcessing/minMax: p, |U|, T) as field_ranges.

init-compressible writes the initial fields of the compressible case (DST_0_DIR: the case's 0/ with the
templates' p, U, T) from an incompressible solution on the same mesh (SRC_TIME_DIR: a time directory of the
overPimpleDyMFoam run, written in ascii): U is copied, p = p_inf + rho_inf p_k (p_k the kinematic
pressure), T = T_inf (p / p_inf)^((gamma - 1) / gamma) (isentropic, the default: uniform entropy and, in
steady flow, uniform total enthalpy) or T_inf (--temperature uniform). p is bounded below by
--p-floor p_inf and |U| above by --u-max |U_inf| (neither bound acted in the runs so far); the ranges and
the number of bounded cells are printed. The incompressible face fields phi and Uf, when present, become
the mass flux rho_inf phi and rhoUf = rho_inf Uf: without them the compressible solver starts from the flux
of the interpolated cell velocities, whose imbalance in the thin cells the density and energy equations
see before the first pressure correction.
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


def read_minmax(case):
    """{field: [(time, min, max)]} from the fieldMinMax function object (postProcessing/minMax/*/)."""
    rows = {}
    for name in sorted(glob.glob(os.path.join(case, "postProcessing", "minMax", "*", "fieldMinMax.dat"))):
        with open(name) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                # time, field, min, (location), max, (location): tab-separated
                parts = [x.strip() for x in line.split("\t") if x.strip()]
                if len(parts) >= 5:
                    rows.setdefault(parts[1], {})[float(parts[0])] = (float(parts[2]), float(parts[4]))
    return {k: [(t,) + v[t] for t in sorted(v)] for k, v in rows.items()}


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
    # the steps at the full time step (after the start-up ramp): their cost alone
    full = max(steps[i][0] - steps[i - 1][0] for i in range(1, n))
    at_dt = [i for i in range(1, n) if steps[i][0] - steps[i - 1][0] > full * (1 - 1e-6)]
    if at_dt:
        k0 = at_dt[0]
        m = n - k0
        result["steps_at_full_dt"] = m
        result["full_dt_s"] = full
        result["cpu_s_per_step_at_full_dt"] = (steps[-1][1] - steps[k0 - 1][1]) / m
        result["wall_s_per_step_at_full_dt"] = (steps[-1][2] - steps[k0 - 1][2]) / m
        result["us_cpu_per_cell_per_step_at_full_dt"] = 1e6 * result["cpu_s_per_step_at_full_dt"] / a.cells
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
    ranges = read_minmax(a.case)
    if ranges:
        result["field_ranges"] = {k: {"min": min(r[1] for r in v), "max": max(r[2] for r in v),
                                      "last_time_s": v[-1][0], "last_min": v[-1][1], "last_max": v[-1][2]}
                                  for k, v in ranges.items()}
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


def read_internal_field(path):
    """(kind, values) of an ascii OpenFOAM volField's internalField: kind 'scalar' or 'vector'; values a
    list of floats or of 3-lists (a uniform field is returned as one value with kind 'uniform-...')."""
    text = open(path).read()
    i = text.index("internalField")
    head = text[i:i + 200]
    m = re.match(r"internalField\s+uniform\s+(\([^)]*\)|[^;\s]+)\s*;", head)
    if m:
        v = m.group(1)
        return ("uniform-vector", [float(x) for x in v.strip("()").split()]) if v.startswith("(") else \
               ("uniform-scalar", float(v))
    m = re.match(r"internalField\s+nonuniform\s+List<(scalar|vector)>\s*(\d+)\s*\(", text[i:])
    if not m:
        raise SystemExit(f"postprocess: cannot read the internalField of {path} (ascii expected)")
    kind, n = m.group(1), int(m.group(2))
    start = i + m.end()
    if kind == "scalar":
        values = [float(x) for x in text[start:text.index(")", start)].split()]
    else:
        end = text.index("\n)", start)
        values = [[float(x) for x in row.split()] for row in re.findall(r"\(([^()]*)\)", text[start:end])]
    if len(values) != n:
        raise SystemExit(f"postprocess: {path}: {len(values)} values, {n} expected")
    return kind, values


def write_internal_field(path, kind, values):
    """Replaces the (uniform) internalField line of the field file at path by the nonuniform list."""
    text = open(path).read()
    m = re.search(r"internalField\s+uniform\s+[^;]*;", text)
    if not m:
        raise SystemExit(f"postprocess: no uniform internalField to replace in {path}")
    if kind == "scalar":
        body = "\n".join(f"{v:.10g}" for v in values)
    else:
        body = "\n".join(f"({v[0]:.10g} {v[1]:.10g} {v[2]:.10g})" for v in values)
    new = f"internalField   nonuniform List<{kind}>\n{len(values)}\n(\n{body}\n)\n;"
    open(path, "w").write(text[:m.start()] + new + text[m.end():])


def scale_face_field(src, dst, factor, dimensions, name):
    """Writes the ascii surface field src scaled by factor (every value of the internal field and of the
    patches) to dst as field name with the given dimensions: the incompressible run's volumetric flux phi
    (m^3/s) becomes the mass flux rho_inf phi, and its face velocity Uf becomes rhoUf."""
    text = open(src).read()
    text = re.sub(r"dimensions\s+\[[^]]*\];", f"dimensions      {dimensions};", text, count=1)
    text = re.sub(r"(\n\s*object\s+)\w+;", rf"\g<1>{name};", text, count=1)
    number = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
    out, pos = [], 0
    # uniform values and nonuniform lists (scalar or vector) after 'internalField' or 'value'
    pattern = re.compile(r"(?:internalField|value)\s+(?:uniform\s+(\([^)]*\)|[^;\s]+)|nonuniform\s+List<\w+>\s*(\d+)\s*\()")
    for m in pattern.finditer(text):
        if m.start() < pos:
            continue
        if m.group(1) is not None:
            a, b = m.start(1), m.end(1)
        else:
            a = m.end()
            depth, b = 1, a
            while depth:
                c = text[b]
                depth += (c == "(") - (c == ")")
                b += 1
            b -= 1
        out.append(text[pos:a])
        out.append(number.sub(lambda v: f"{float(v.group(0)) * factor:.10g}", text[a:b]))
        pos = b
    out.append(text[pos:])
    open(dst, "w").write("".join(out))


def init_compressible(a):
    pk_kind, pk = read_internal_field(os.path.join(a.src, "p"))
    u_kind, u = read_internal_field(os.path.join(a.src, "U"))
    if pk_kind != "scalar" or u_kind != "vector":
        raise SystemExit(f"postprocess: {a.src}: nonuniform p and U expected")
    _, u_ref = read_internal_field(os.path.join(a.dst, "U"))
    v_inf = math.sqrt(sum(x * x for x in u_ref))
    u_max = a.u_max * v_inf
    n_u = 0
    for row in u:
        mag = math.sqrt(sum(x * x for x in row))
        if mag > u_max:
            n_u += 1
            row[:] = [x * u_max / mag for x in row]
    p_floor = a.p_floor * a.p_inf
    p = [a.p_inf + a.rho_inf * v for v in pk]
    n_p = sum(1 for v in p if v < p_floor)
    p = [max(v, p_floor) for v in p]
    k = (a.gamma - 1.0) / a.gamma
    t = [a.t_inf * (v / a.p_inf) ** k for v in p] if a.temperature == "isentropic" else [a.t_inf] * len(p)
    # the incompressible run's fluxes: without them the compressible solver starts from the flux of the
    # interpolated cell velocities, whose imbalance in the thin cells of the wing-layer sheet (and at the
    # walls) the density and energy equations see before the first pressure correction
    for src, dst, dims in (("phi", "phi", "[1 0 -1 0 0 0 0]"), ("Uf", "rhoUf", "[1 -2 -1 0 0 0 0]")):
        if os.path.exists(os.path.join(a.src, src)):
            scale_face_field(os.path.join(a.src, src), os.path.join(a.dst, dst), a.rho_inf, dims, dst)
    write_internal_field(os.path.join(a.dst, "U"), "vector", u)
    write_internal_field(os.path.join(a.dst, "p"), "scalar", p)
    write_internal_field(os.path.join(a.dst, "T"), "scalar", t)
    mags = [math.sqrt(sum(x * x for x in row)) for row in u]
    print(f"init-compressible: {len(p)} cells from {a.src}: p_k {min(pk):.6g}..{max(pk):.6g} m^2/s^2 -> "
          f"p {min(p):.6g}..{max(p):.6g} Pa ({n_p} cells raised to {p_floor:.6g}); T {min(t):.6g}..{max(t):.6g} K "
          f"({a.temperature}); |U| {min(mags):.6g}..{max(mags):.6g} m/s ({n_u} cells bounded to {u_max:.6g})")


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
    c = sub.add_parser("init-compressible")
    c.add_argument("src", help="time directory of the incompressible run (ascii p, U)")
    c.add_argument("dst", help="the compressible case's 0/ (p, U, T templates, overwritten)")
    c.add_argument("--rho-inf", type=float, required=True)
    c.add_argument("--p-inf", type=float, default=101325.0)
    c.add_argument("--t-inf", type=float, default=288.15)
    c.add_argument("--gamma", type=float, default=1.4)
    c.add_argument("--temperature", choices=("isentropic", "uniform"), default="isentropic")
    c.add_argument("--p-floor", type=float, default=0.5, help="lower bound of p as a fraction of p_inf")
    c.add_argument("--u-max", type=float, default=3.0, help="upper bound of |U| as a multiple of |U_inf|")
    a = p.parse_args()
    {"summary": summary, "plot": plot, "init-compressible": init_compressible}[a.command](a)


if __name__ == "__main__":
    sys.exit(main())

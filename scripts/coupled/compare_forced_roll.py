#!/usr/bin/env python3
"""Acceptance check of issue 5: the same forced roll computed by rolling the whole mesh rigidly and by
moving only the near-body grid inside a fixed background gives Cl(t) within 1 %.

    compare_forced_roll.py RIGID/history.csv OVERSET/history.csv [--period-steps N] [--csv OUT.csv]

Reads the two unsteady histories of `wingrock solve` (docs/file-formats.md, "Unsteady history CSV"), takes
the last full period (N steps, default: all steps of the shorter run if fewer than 2 N), and prints
  max |Cl_overset - Cl_rigid| / max |Cl_rigid|   (the 1 % criterion, relative to the Cl amplitude),
the same for CL, and the mean wall seconds per step of each run. --csv writes t, phi, Cl_rigid, Cl_overset.
"""
import argparse
import csv
import sys


def read(path):
    rows = []
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    for r in csv.DictReader(lines):
        rows.append({k: float(v) for k, v in r.items()})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rigid")
    ap.add_argument("overset")
    ap.add_argument("--period-steps", type=int, default=0)
    ap.add_argument("--csv")
    a = ap.parse_args()
    r, o = read(a.rigid), read(a.overset)
    n = min(len(r), len(o))
    if n == 0:
        sys.exit("no steps")
    for k in range(n):
        if abs(r[k]["t"] - o[k]["t"]) > 1e-12 or abs(r[k]["phi"] - o[k]["phi"]) > 1e-12:
            sys.exit(f"step {k + 1}: the runs have different t or phi")
    first = n - a.period_steps if a.period_steps and n >= 2 * a.period_steps else 0
    window = range(first, n)
    for name in ("Cl", "CL"):
        scale = max(abs(r[k][name]) for k in window)
        diff = max(abs(o[k][name] - r[k][name]) for k in window)
        print(f"{name}: max |overset - rigid| / max |rigid| = {diff / scale:.4%} over steps {first + 1}..{n} "
              f"(max |rigid| = {scale:.6g})")
    for label, rows in (("rigid", r), ("overset", o)):
        print(f"{label}: {sum(x['step_s'] for x in rows) / len(rows):.2f} s per step, "
              f"assembly {sum(x['assembly_s'] for x in rows) / max(1e-300, sum(x['step_s'] for x in rows)):.1%} of it, "
              f"max orphans {max(int(x['orphan_cells']) for x in rows)}")
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("t,phi,Cl_rigid,Cl_overset\n")
            for k in range(n):
                f.write(f"{r[k]['t']:.17g},{r[k]['phi']:.17g},{r[k]['Cl']:.17g},{o[k]['Cl']:.17g}\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Where a symmetric overset flow is not symmetric (issue 5, docs/verification/coupled.md, test D).

Reads a wingrock CGNS solution (`wingrock solve ... --out DIR` writes DIR/solution.cgns, HDF5 CGNS) of a
case whose exact flow is symmetric in y (docs/verification/data/overset-symmetry/test-d.toml), pairs the
near-body grid's cells with their mirror cells (kd-tree on (x, -y, z); the grid is symmetric, so the pairs
are exact and the script prints the largest pairing distance), and prints the asymmetry: half the pressure
difference over q, and the symmetric part of the y velocity, binned by distance from the wing, by x, by
overset role; then the 15 most asymmetric cells.

    python3 scripts/coupled/mirror_asymmetry.py DIR/solution.cgns [--speed 68.06] [--density 1.225]
"""
import argparse

import h5py
import numpy as np
from scipy.spatial import cKDTree

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("cgns")
parser.add_argument("--speed", type=float, default=68.06, help="free-stream speed, m/s (q = rho V^2 / 2)")
parser.add_argument("--density", type=float, default=1.225, help="free-stream density, kg/m^3")
args = parser.parse_args()

f = h5py.File(args.cgns, "r")
z = f["Base/Zone"]
coordinate = lambda n: np.array(z["GridCoordinates/Coordinate" + n][" data"])
X, Y, Z = coordinate("X"), coordinate("Y"), coordinate("Z")
con = np.array(z["Cells_hexa_1/ElementConnectivity"][" data"]).reshape(-1, 8) - 1
cx, cy, cz = X[con].mean(1), Y[con].mean(1), Z[con].mean(1)
fs = z["FlowSolution"]
g = lambda n: np.array(fs[n][" data"])
comp, role, p, v = g("OversetComponent"), g("OversetRole"), g("Pressure"), g("VelocityY")
print("cells", len(cx), "components", np.unique(comp, return_counts=True), "roles", np.unique(role, return_counts=True))
wing = np.where(comp == comp.max())[0]
d, j = cKDTree(np.c_[cx[wing], cy[wing], cz[wing]]).query(np.c_[cx[wing], -cy[wing], cz[wing]])
print("mirror match max distance", d.max())
m = wing[j]
dp = (p[wing] - p[m]) / 2
dv = (v[wing] + v[m]) / 2
q = 0.5 * args.density * args.speed**2
r = np.sqrt(cy[wing] ** 2 + cz[wing] ** 2)
for lo, hi in [(0, 0.05), (0.05, 0.15), (0.15, 0.3), (0.3, 0.6), (0.6, 1.0), (1.0, 3)]:
    s = (r >= lo) & (r < hi) & (cx[wing] > 0) & (cx[wing] < 1.09)
    if s.sum():
        print(f"over wing r {lo}-{hi}: n {s.sum():6d} rms dp/q {np.sqrt(np.mean(dp[s]**2))/q:.2e}  "
              f"rms sym-v {np.sqrt(np.mean(dv[s]**2)):.3e} m/s")
for lo, hi in [(-2, 0), (0, 1.09), (1.09, 2.5), (2.5, 6)]:
    s = (cx[wing] >= lo) & (cx[wing] < hi)
    if s.sum():
        print(f"x {lo}-{hi}: n {s.sum():6d} rms dp/q {np.sqrt(np.mean(dp[s]**2))/q:.2e} max {np.abs(dp[s]).max()/q:.2e}")
rw = role[wing]
for rr in np.unique(rw):
    s = rw == rr
    print("role", rr, "n", s.sum(), "rms dp/q %.2e" % (np.sqrt(np.mean(dp[s] ** 2)) / q))
for i in np.argsort(-np.abs(dp))[:15]:
    print("cell x %.3f y %.3f z %.3f dp/q %.3e role %d" % (cx[wing[i]], cy[wing[i]], cz[wing[i]], dp[i] / q, rw[i]))

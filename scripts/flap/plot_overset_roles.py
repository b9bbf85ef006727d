#!/usr/bin/python3
"""Overset roles on the cut y = 0.65 s through the starboard flap of the delta65 wing (wing frame).

Input: the CSV files that tests/fullorder/flap_mesh_test.cpp writes with FLAP_TEST_DUMP=<dir>
(flap_roles_eta-5.csv, flap_roles_eta0.csv, flap_roles_eta5.csv: one x-z face per lattice cell the plane
crosses, with the cell's component and role). Output: <dir>/flap_overset_roles.png, two rows (the wing
grid, the flap grid) by one column per deflection.

  FLAP_TEST_DUMP=/tmp/flap build-flap/tests/fullorder_flap_mesh_test --gtest_filter=*Overset*
  /usr/bin/python3 scripts/flap/plot_overset_roles.py /tmp/flap docs/verification/flap-overset-roles.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
from matplotlib.patches import Patch

COLOURS = {"field": "#d9d9d9", "receptor": "#3b7dd8", "hole": "#ffffff", "orphan": "#e41a1c"}


def main():
    folder = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else folder + "/flap_overset_roles.png"
    etas = [-5, 0, 5]
    fig, axes = plt.subplots(2, len(etas), figsize=(5.2 * len(etas), 5.0), sharex=True, sharey=True)
    for col, eta in enumerate(etas):
        with open(f"{folder}/flap_roles_eta{eta}.csv") as f:
            rows = list(csv.DictReader(f))
        for row_index, component in enumerate(["wing", "flap_starboard"]):
            ax = axes[row_index][col]
            polys, colours = [], []
            for r in rows:
                if r["component"] != component:
                    continue
                polys.append([(1e3 * float(r[f"x{k}"]), 1e3 * float(r[f"z{k}"])) for k in range(4)])
                colours.append(COLOURS[r["role"]])
            ax.add_collection(PolyCollection(polys, facecolors=colours, edgecolors="#555555", linewidths=0.15))
            ax.set_xlim(415, 525)
            ax.set_ylim(-16, 16)
            ax.set_aspect("equal")
            ax.set_title(f"{'wing grid' if component == 'wing' else 'starboard flap grid'}, eta = {eta} deg (TE {'up' if eta > 0 else 'down' if eta < 0 else 'level'})", fontsize=9)
            if row_index == 1:
                ax.set_xlabel("x (mm)")
            if col == 0:
                ax.set_ylabel("z (mm)")
    fig.legend(handles=[Patch(facecolor=c, edgecolor="#555555", label=k) for k, c in COLOURS.items()],
               loc="upper center", ncol=4, fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.93), h_pad=1.5)
    fig.savefig(out, dpi=150)
    print(out)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Figure of the whole-mesh vs near-body forced roll (docs/verification/coupled.md, "Session 11"):
Cl(t) of both runs and their difference over max |Cl_A|, from the CSVs of compare_forced_roll.py --csv.

    plot_whole_vs_nearbody.py TIGHT.csv [LOOSE.csv] --out FIG.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read(path):
    r = list(csv.DictReader(open(path)))
    return ([float(x["t"]) for x in r], [float(x["Cl_rigid"]) for x in r], [float(x["Cl_overset"]) for x in r])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tight", help="8 inner iterations per step")
    ap.add_argument("loose", nargs="?", help="at most 20 inner iterations to 2 orders")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    runs = [(a.tight, "8 inner iterations per step", "-")]
    if a.loose:
        runs.insert(0, (a.loose, "at most 20 inner its to 2 orders (2-4 used)", "--"))
    for path, label, style in runs:
        t, ca, cb = read(path)
        if style == "-":
            ax[0].plot(t, ca, "k-", label="A: whole composite rolls rigidly (8 its)")
            ax[0].plot(t, cb, "r--", label="B: near-body grid rolls in the fixed background (8 its)")
        scale = max(abs(v) for v in ca)
        ax[1].plot(t, [(y - x) / scale * 100 for x, y in zip(ca, cb)], style, label=label)
    ax[0].set_ylabel("Cl")
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    ax[1].set_ylabel("(Cl_B - Cl_A) / max|Cl_A|  [%]")
    ax[1].set_xlabel("t [s]")
    for y in (1, -1):
        ax[1].axhline(y, color="g", lw=0.8)
    ax[1].axvspan(t[len(t) // 2 - 1], t[-1], color="0.9")
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    fig.suptitle("delta80, forced roll 5 deg at 2.72 Hz, alpha 20, M 0.2 (Euler), 209 877 cells; second period shaded",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()

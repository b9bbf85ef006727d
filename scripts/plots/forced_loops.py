"""Cl-phi loops of forced-oscillation records with their Fourier ellipses (seed 002 Fig. 10).

usage: forced_loops.py OUT_DIR
reads OUT_DIR/forced_loops.csv, forced_ellipses.csv and derivatives.json (wingrock derivatives --out);
writes OUT_DIR/forced_loops.{png,svg}: one panel per forced record (the first 16), samples after the
transient in colour, the dropped transient in grey, the harmonically equivalent ellipse in black with
an arrow giving the sense of rotation (clockwise = Clp_eff > 0, energy taken from the flow).
"""
import csv
import math
import os
import sys
from collections import OrderedDict

from _common import load_summary, plt, save

MAX_PANELS = 16


def read_by_record(path, columns):
    out = OrderedDict()
    with open(path, encoding="utf-8") as stream:
        for row in csv.DictReader(stream):
            entry = out.setdefault(row["record"], {c: [] for c in columns})
            for c in columns:
                entry[c].append(float(row[c]))
    return out


def main(out_dir):
    summary = load_summary(os.path.join(out_dir, "derivatives.json"))
    loops = read_by_record(os.path.join(out_dir, "forced_loops.csv"), ("phi_deg", "cl", "used"))
    ellipses = read_by_record(os.path.join(out_dir, "forced_ellipses.csv"), ("phi_deg", "cl"))
    records = summary["records"][:MAX_PANELS]
    if not records:
        return
    cols = min(4, len(records))
    rows = math.ceil(len(records) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.2 * rows), squeeze=False)
    for ax in axes.flat[len(records):]:
        ax.set_visible(False)
    for ax, rec in zip(axes.flat, records):
        name = rec["name"]
        data = loops[name]
        used = [u > 0.5 for u in data["used"]]
        ax.plot([p for p, u in zip(data["phi_deg"], used) if not u], [c for c, u in zip(data["cl"], used) if not u],
                color="0.75", linewidth=0.6, label="transient")
        ax.plot([p for p, u in zip(data["phi_deg"], used) if u], [c for c, u in zip(data["cl"], used) if u],
                color="tab:blue", linewidth=0.6, label="data")
        e = ellipses[name]
        ax.plot(e["phi_deg"], e["cl"], color="black", linewidth=1.3, label="Fourier ellipse")
        # Arrow along the ellipse at theta = 0 (top of the phi range midpoint) in the direction of time.
        i = len(e["phi_deg"]) // 16
        ax.annotate("", xy=(e["phi_deg"][i + 1], e["cl"][i + 1]), xytext=(e["phi_deg"][i], e["cl"][i]),
                    arrowprops={"arrowstyle": "-|>", "color": "black"})
        clp = rec["Clp_eff"]
        ax.set_title(f"{name}: alpha {rec['alpha_deg']:g} deg, {rec['frequency_hz']:g} Hz\n"
                     f"Clp_eff = {clp:.4g} +- {rec['Clp_eff_std']:.2g} ({rec['rotation_sense']})", fontsize=8)
        ax.set_xlabel("phi [deg]", fontsize=8)
        ax.set_ylabel("Cl", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(fontsize=6)
    fig.tight_layout()
    save(fig, out_dir, "forced_loops")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

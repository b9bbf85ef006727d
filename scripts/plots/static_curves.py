"""Static rolling-moment curves Cl_st(phi) per alpha with their equilibria (seed 002 Fig. 5).

usage: static_curves.py OUT_DIR
reads OUT_DIR/static_points.csv, static_curves.csv and derivatives.json (wingrock derivatives --out);
writes OUT_DIR/static_curves.{png,svg}: points, fitted curve with a 1-sigma band, equilibria as filled
(stable, dCl/dphi < 0) or open (unstable) markers with 1-sigma horizontal error bars.
"""
import csv
import os
import sys
from collections import OrderedDict

from _common import load_summary, plt, save


def read_by_alpha(path, columns):
    out = OrderedDict()
    with open(path, encoding="utf-8") as stream:
        for row in csv.DictReader(stream):
            entry = out.setdefault(round(float(row["alpha_deg"]), 6), {c: [] for c in columns})
            for c in columns:
                entry[c].append(float(row[c]))
    return out


def main(out_dir):
    summary = load_summary(os.path.join(out_dir, "derivatives.json"))
    points = read_by_alpha(os.path.join(out_dir, "static_points.csv"), ("phi_deg", "cl"))
    curves = read_by_alpha(os.path.join(out_dir, "static_curves.csv"), ("phi_deg", "cl_fit", "cl_fit_std"))
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, group in enumerate(summary["static"]):
        color = colors[i % len(colors)]
        alpha = group["alpha_deg"]
        p = points[round(alpha, 6)]  # the CSV holds 12 digits, the JSON 17
        c = curves[round(alpha, 6)]
        ax.plot(p["phi_deg"], p["cl"], "s", color=color, markersize=3.5)
        lo = [v - s for v, s in zip(c["cl_fit"], c["cl_fit_std"])]
        hi = [v + s for v, s in zip(c["cl_fit"], c["cl_fit_std"])]
        ax.fill_between(c["phi_deg"], lo, hi, color=color, alpha=0.2, linewidth=0)
        ax.plot(c["phi_deg"], c["cl_fit"], color=color, linewidth=1.2,
                label=f"alpha = {alpha:g} deg (degree {group['degree']})")
        for e in group["equilibria"]:
            ax.errorbar([e["phi_deg"]], [0.0], xerr=[e["phi_std_deg"] or 0.0], fmt="o", color=color, capsize=3,
                        markerfacecolor=color if e["stable"] else "white", markersize=7)
    title = "static curves: filled = stable equilibrium, open = unstable"
    pf = summary.get("pitchfork")
    if pf:
        title += f"\npitchfork at alpha = {pf['alpha_deg']:.3f} +- {pf['alpha_deg_std']:.2g} deg"
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_xlabel("phi [deg]")
    ax.set_ylabel("Cl (static)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=10)
    save(fig, out_dir, "static_curves")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

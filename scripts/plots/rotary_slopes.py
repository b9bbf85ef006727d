"""Rotary-balance data: Cl against Omega_hat = Omega b / (2 V) with the fitted lines, and the slope
dCl/dOmega_hat against alpha (seed 002 Fig. 11; positive slope = propelling, autorotation).

usage: rotary_slopes.py OUT_DIR
reads OUT_DIR/rotary_points.csv and derivatives.json (wingrock derivatives --out); writes
OUT_DIR/rotary_slopes.{png,svg}.
"""
import csv
import os
import sys
from collections import OrderedDict

from _common import load_summary, plt, save


def main(out_dir):
    summary = load_summary(os.path.join(out_dir, "derivatives.json"))
    data = OrderedDict()
    with open(os.path.join(out_dir, "rotary_points.csv"), encoding="utf-8") as stream:
        for row in csv.DictReader(stream):
            entry = data.setdefault(row["record"], {"omega_hat": [], "cl": []})
            entry["omega_hat"].append(float(row["omega_hat"]))
            entry["cl"].append(float(row["cl"]))
    fig, (ax_cl, ax_s) = plt.subplots(1, 2, figsize=(12, 4.8))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, rec in enumerate(summary["rotary"]):
        color = colors[i % len(colors)]
        d = data[rec["name"]]
        ax_cl.plot(d["omega_hat"], d["cl"], "o", color=color, markersize=4)
        xs = [rec["omega_hat_min"], rec["omega_hat_max"]]
        ax_cl.plot(xs, [rec["Cl0"] + rec["Cl_Omega"] * x for x in xs], color=color, linewidth=1.2,
                   label=f"{rec['name']}: alpha {rec['alpha_deg']:g} deg")
    recs = sorted(summary["rotary"], key=lambda r: r["alpha_deg"])
    ax_s.errorbar([r["alpha_deg"] for r in recs], [r["Cl_Omega"] for r in recs],
                  yerr=[r["Cl_Omega_std"] or 0.0 for r in recs], marker="o", capsize=3, linewidth=1.0)
    ax_s.axhline(0.0, color="black", linewidth=0.6)
    ax_cl.set_xlabel("Omega_hat = Omega b / (2 V)")
    ax_cl.set_ylabel("Cl")
    ax_cl.legend(fontsize=7)
    ax_s.set_xlabel("alpha [deg]")
    ax_s.set_ylabel("dCl / dOmega_hat (> 0: propelling)")
    for ax in (ax_cl, ax_s):
        ax.grid(True, alpha=0.3)
    ax_cl.set_title("rotary balance", fontsize=10)
    ax_s.set_title("autorotation indicator (error bars: 1 standard error)", fontsize=10)
    save(fig, out_dir, "rotary_slopes")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

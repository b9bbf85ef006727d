"""In-phase and out-of-phase roll derivatives against alpha with 1-sigma error bars (seed 002 Fig. 6).

usage: derivatives_vs_alpha.py OUT_DIR
reads OUT_DIR/derivatives.json (wingrock derivatives --out); writes OUT_DIR/derivatives_vs_alpha.{png,svg}:
Cl_beta (upper) and Clp_eff = Cl_p + Cl_betadot sin(alpha) (lower), one series per (frequency,
amplitude, phi0); Clp_eff > 0 is negative damping (wing-rock onset).
"""
import os
import sys
from collections import OrderedDict

from _common import load_summary, plt, save


def main(out_dir):
    summary = load_summary(os.path.join(out_dir, "derivatives.json"))
    series = OrderedDict()
    for rec in summary["records"]:
        key = (rec["frequency_hz"], rec["amplitude_deg"], rec["phi0_deg"])
        series.setdefault(key, []).append(rec)
    fig, (ax_b, ax_p) = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for (f, a, p0), recs in series.items():
        recs = sorted(recs, key=lambda r: r["alpha_deg"])
        alpha = [r["alpha_deg"] for r in recs]
        label = f"f = {f:g} Hz, dphi = {a:g} deg, phi0 = {p0:g} deg"

        def values(key):
            return ([r[key] if r[key] is not None else float("nan") for r in recs],
                    [r[key + "_std"] if r[key + "_std"] is not None else 0.0 for r in recs])

        b, b_std = values("Cl_beta")
        c, c_std = values("Clp_eff")
        ax_b.errorbar(alpha, b, yerr=b_std, marker="^", capsize=3, linewidth=1.0, label=label)
        ax_p.errorbar(alpha, c, yerr=c_std, marker="o", capsize=3, linewidth=1.0, label=label)
    for ax in (ax_b, ax_p):
        ax.axhline(0.0, color="black", linewidth=0.6)
        ax.grid(True, alpha=0.3)
    ax_b.set_ylabel("Cl_beta [1/rad]")
    ax_p.set_ylabel("Cl_p + Cl_betadot sin(alpha) [1/rad]")
    ax_p.set_xlabel("alpha [deg]")
    ax_b.legend(fontsize=7)
    ax_b.set_title("forced-oscillation derivatives (error bars: 1 standard error)", fontsize=10)
    save(fig, out_dir, "derivatives_vs_alpha")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

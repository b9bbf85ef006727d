"""Identified model against the campaign data, one figure per record, from a wingrock identify run.

usage: model_vs_data.py MODEL_VS_DATA_CSV IDENTIFY_JSON OUT_DIR
The CSV has columns record,kind,alpha_deg,holdout,t_s,phi_deg,cl_data,cl_model (t_s empty for static
points). Writes OUT_DIR/model_vs_data_<record>.{png,svg}: for forced and free records Cl(t) (data and
model) and the Cl-phi loop; for static records Cl(phi). Hold-out records say so in the title.
"""
import csv
import sys
from collections import OrderedDict

from _common import load_summary, plt, save


def read_records(path):
    records = OrderedDict()
    with open(path, encoding="utf-8", newline="") as stream:
        for row in csv.DictReader(stream):
            r = records.setdefault(row["record"], {"kind": row["kind"], "alpha": float(row["alpha_deg"]),
                                                    "holdout": row["holdout"] == "1",
                                                    "t": [], "phi": [], "data": [], "model": []})
            r["t"].append(float(row["t_s"]) if row["t_s"] else None)
            r["phi"].append(float(row["phi_deg"]))
            r["data"].append(float(row["cl_data"]))
            r["model"].append(float(row["cl_model"]))
    return records


def safe(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def main(csv_path, summary_path, out_dir):
    summary = load_summary(summary_path)
    nrmse = {r["name"]: r["nrmse"] for r in summary.get("records", [])}
    for name, r in read_records(csv_path).items():
        title = f"{name}: {r['kind']}, alpha = {r['alpha']:g} deg, {summary['model']} model"
        if nrmse.get(name) is not None:
            title += f", NRMSE {nrmse[name]:.3g}"
        if r["holdout"]:
            title += " (hold-out)"
        if r["kind"] == "static":
            fig, ax = plt.subplots(figsize=(6.5, 4.5))
            order = sorted(range(len(r["phi"])), key=lambda i: r["phi"][i])
            ax.plot([r["phi"][i] for i in order], [r["data"][i] for i in order], "o", color="tab:blue",
                    markersize=4, label="data")
            ax.plot([r["phi"][i] for i in order], [r["model"][i] for i in order], "-", color="tab:red",
                    label="model")
            ax.set_xlabel("roll angle phi [deg]")
            ax.set_ylabel("rolling moment Cl")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
            ax.set_title(title, fontsize=9)
        else:
            fig, (ax_t, ax_loop) = plt.subplots(1, 2, figsize=(12, 4.5))
            ax_t.plot(r["t"], r["data"], color="tab:blue", linewidth=0.8, label="data")
            ax_t.plot(r["t"], r["model"], color="tab:red", linewidth=1.0, linestyle="--", label="model")
            ax_t.set_xlabel("time [s]")
            ax_t.set_ylabel("rolling moment Cl")
            ax_t.grid(True, alpha=0.3)
            ax_t.legend(fontsize=8)
            ax_loop.plot(r["phi"], r["data"], color="tab:blue", linewidth=0.8, label="data")
            ax_loop.plot(r["phi"], r["model"], color="tab:red", linewidth=1.0, linestyle="--", label="model")
            ax_loop.set_xlabel("roll angle phi [deg]")
            ax_loop.set_ylabel("rolling moment Cl")
            ax_loop.grid(True, alpha=0.3)
            fig.suptitle(title, fontsize=10)
        save(fig, out_dir, "model_vs_data_" + safe(name))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3])

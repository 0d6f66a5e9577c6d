"""Rc / Rt against each contact term's parameter, one curve per term, with the direct and
the Brazilian tensile strength (docs/scripts/rc_rt_map.sh)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
labels = {"rolling": "rolling resistance, mu 0.2 (x: mu_r)",
          "rolling_mu1": "rolling resistance, mu 1.0 (x: mu_r)",
          "rolling_held": "rolling resistance, mu_r 3, ks = kn / 4 (x: contact friction mu)",
          "flat_joint": "flat joint, 4 elements (x: radius multiplier)",
          "bond_range": "bond interaction range (x: gap / mean radius)"}
fig, axes = plt.subplots(1, 2, figsize=(12, 5.8), sharex=True)
for ax, col, what in ((axes[0], "Rc_over_Rt", "direct tension"),
                      (axes[1], "Rc_over_Rt_brazilian", "Brazilian")):
    for mech, label in labels.items():
        pts = [(float(r["value"]), float(r[col])) for r in rows
               if r["mechanism"] == mech and r[col] != "nan"]
        if pts:
            ax.plot(*zip(*sorted(pts)), "o-", label=label)
    point = [float(r[col]) for r in rows if r["mechanism"] == "point" and r[col] != "nan"]
    if point:
        ax.axhline(point[0], color="grey", ls="--", label=f"point bond (paper): {point[0]:.1f}")
    ax.axhline(17.0, color="k", ls=":", label="Table 1: 170 / 10 = 17")
    ax.set_xscale("log")
    ax.set_xlabel("the term's parameter")
    ax.set_ylabel(f"Rc / Rt (unconfined / {what})")
    ax.set_title(f"Rt from {what}")
    ax.grid(True, which="both", alpha=0.3)
handles, names = axes[0].get_legend_handles_labels()
fig.legend(handles, names, fontsize=8, loc="lower center", ncol=3)
fig.suptitle("Table 4 recipe: how far each term moves Rc / Rt")
fig.tight_layout(rect=(0, 0.13, 1, 1))
fig.savefig(sys.argv[2], dpi=120)

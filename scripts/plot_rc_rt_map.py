"""Rc / Rt against each contact term's parameter, one curve per term (scripts/rc_rt_map.sh)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
point = [float(r["Rc_over_Rt"]) for r in rows if r["mechanism"] == "point"]
labels = {"rolling": "rolling resistance, mu 0.2 (x: mu_r)",
          "rolling_mu1": "rolling resistance, mu 1.0 (x: mu_r)",
          "flat_joint": "flat joint, 4 elements (x: radius multiplier)",
          "bond_range": "bond interaction range (x: gap / mean radius)"}
fig, ax = plt.subplots(figsize=(7.5, 4.8))
for mech, label in labels.items():
    pts = [(float(r["value"]), float(r["Rc_over_Rt"])) for r in rows
           if r["mechanism"] == mech and r["Rc_over_Rt"] != "nan"]
    if pts:
        ax.plot(*zip(*sorted(pts)), "o-", label=label)
if point:
    ax.axhline(point[0], color="grey", ls="--", label=f"point bond (paper): {point[0]:.1f}")
ax.axhline(17.0, color="k", ls=":", label="Table 1: 170 / 10 = 17")
ax.set_xscale("log")
ax.set_xlabel("the term's parameter")
ax.set_ylabel("Rc / Rt (unconfined / direct tension)")
ax.set_title("Table 4 recipe: how far each term moves Rc / Rt")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)

"""Side by side: the headline figures of cap-cover results folders (one column each).

  python3 docs/scripts/compare_cap_cover.py results/cap_cover_s1 results/cap_cover_table1_clay_s1 ...

First crack (displacement, position across the plate, mode), the load at 19 cm (the paper's
DEM end, interpolated in history.csv) and at the end, the largest load, the bonds broken in
tension and in shear, the bonds kept at their shear limit, the deepest crack and the run's
wall time."""
import csv
import json
import sys


def load_at(folder, d):
    rows = list(csv.DictReader(open(f"{folder}/history.csv")))
    pts = [(float(r["plate_displacement_m"]), float(r["plate_load_kPa"])) for r in rows
           if r.get("stage") == "lift" and r["plate_displacement_m"] not in ("", "nan")]
    for (d0, l0), (d1, l1) in zip(pts, pts[1:]):
        if d0 <= d <= d1 and d1 > d0:
            return l0 + (l1 - l0) * (d - d0) / (d1 - d0)
    return float("nan")


rows = [("first crack (cm)", lambda s, f: f"{100 * s['first_crack_displacement_m']:.2f}"),
        ("first crack x (m)", lambda s, f: f"{s['first_crack_x_m']:+.2f}"),
        ("first crack mode", lambda s, f: s["first_crack_mode"]),
        ("load at 19 cm (kN/m2)", lambda s, f: f"{load_at(f, 0.19):.1f}"),
        ("load at 25 cm (kN/m2)", lambda s, f: f"{s['final_load_kPa']:.1f}"),
        ("max load (kN/m2)", lambda s, f: f"{s['max_load_kPa']:.1f} at {100 * s['displacement_at_max_load_m']:.1f} cm"),
        ("bonds broken tensile / shear", lambda s, f: f"{s['broken_bonds_tensile']} / {s['broken_bonds_shear']}"),
        ("bonds at their shear limit", lambda s, f: f"{s['bonds_yielded_in_shear']}"),
        ("deepest crack / clay thickness", lambda s, f: f"{s['crack_depth_ratio']:.2f}"),
        ("wall time (s)", lambda s, f: f"{s['wall_time_s']:.0f}")]
folders = sys.argv[1:]
S = [json.load(open(f"{f}/summary.json")) for f in folders]
print("| figure | " + " | ".join(f.rstrip("/").split("/")[-1] for f in folders) + " |")
print("|---|" + "---|" * len(folders))
for name, get in rows:
    print(f"| {name} | " + " | ".join(get(s, f) for s, f in zip(S, folders)) + " |")

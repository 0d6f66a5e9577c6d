#!/usr/bin/env python3
"""The grain-size convergence tables of docs/validation.md ("Grain size") from a study's
folder: the bursting test's or the trough cover's.

    claydem study scenarios/studies/cap_cover_grain_size.toml --threads 2
    python3 docs/scripts/grain_size_doc.py results/cap_cover_grain_size [figure.png]
    claydem study scenarios/studies/cover_trough_grain_size.toml --threads 2
    python3 docs/scripts/grain_size_doc.py results/cover_trough_grain_size [figure.png]

Prints, per grain scale f (the study's axis cover.grain_scale), the mean +- sample sd over
the seeds of each figure, the first cracks' faces and places (from each run's summary.json),
and a verdict per figure (with a second argument, the chart of six of them against the
clay's mean diameter, each seed a dot, the means joined, a bar of plus and minus one sd): "converged" where the means at every f lie within twice the
largest sd of one another (the scatter of three seeds), else the figure's change from the
coarsest to the finest grains and whether it moves monotonically with the grain size.
"""
import csv
import json
import math
import os
import statistics
import sys

FIGURES = [
    ("first_crack_displacement_m", "first crack (cm)", 100.0),
    ("first_crack_offset_ratio", "first crack's distance from the axis / half plate", 1.0),
    ("first_crack_depth_ratio", "first crack's depth / clay", 1.0),
    ("weight_load_kPa", "load at rest (kN/m2)", 1.0),
    ("load_at_19_cm_kPa", "load at 19 cm (kN/m2)", 1.0),
    ("final_load_kPa", "load at the end (kN/m2)", 1.0),
    ("max_load_kPa", "largest load (kN/m2)", 1.0),
    ("crack_depth_ratio", "deepest crack / clay", 1.0),
    ("cracks_axial", "cracks axial", 1.0),
    ("cracks_at_plate_edges", "cracks at the edges", 1.0),
    ("cracks_beyond_plate", "cracks beyond", 1.0),
    ("broken_bonds_tensile", "clay bonds broken", 1.0),
    ("seal_ligament_m", "seal ligament (cm)", 100.0),
    ("seal_ligament_grains", "seal ligament (grains)", 1.0),
    ("tightness_margin", "tightness margin (x below threshold)", 1.0),
    ("equivalent_conductivity_final_m_per_s", "k_eq at the end (1e-9 m/s)", 1e9),
    ("quasi_static_error_max", "quasi-static departure (%)", 100.0),
    ("steps", "steps (thousands)", 1e-3),
    ("wall_time_s", "wall time (s)", 1.0),
]
COST = {"steps", "wall_time_s", "quasi_static_error_max"}


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def fmt(values):
    if not values:
        return "-"
    m = statistics.mean(values)
    big = abs(m) >= 100.0  # (counts and times: whole numbers)
    text = f"{m:,.0f}" if big else f"{m:.3g}"
    if len(values) < 2:
        return text
    sd = statistics.stdev(values)
    return text + (f" ± {sd:,.0f}" if big else f" ± {sd:.2g}")


def rows_of_runs(folder):
    """The study's rows from its runs' summary.json files (before study.csv is written)."""
    rows = []
    base = os.path.join(folder, "runs")
    for name in sorted(os.listdir(base)):
        path = os.path.join(base, name, "summary.json")
        if not os.path.exists(path):
            continue
        s = json.load(open(path))
        row = {k: v for k, v in s.items() if not isinstance(v, (dict, list))}
        for o in s.get("overrides", []):
            key, _, value = o.partition("=")
            if key.endswith("grain_scale"):
                row[key] = value
        row.update(seed=str(s["seed"]), status="ran", folder=os.path.join("runs", name))
        rows.append(row)
    return rows


def main(folder):
    path = os.path.join(folder, "study.csv")
    rows = list(csv.DictReader(open(path))) if os.path.exists(path) else rows_of_runs(folder)
    axis = next(k for k in rows[0] if k.endswith("grain_scale"))
    # (a figure the study did not collect is read from each run's summary.json)
    for r in rows:
        if r.get("folder") and r["status"] in ("ran", "reused"):
            s = json.load(open(os.path.join(folder, r["folder"], "summary.json")))
            for key, _, _ in FIGURES:
                if key not in r and isinstance(s.get(key), (int, float)):
                    r[key] = str(s[key])
    scales = sorted({float(r[axis]) for r in rows}, reverse=True)
    by = {f: [r for r in rows if float(r[axis]) == f and r["status"] in ("ran", "reused")]
          for f in scales}
    most = max(len(by[f]) for f in scales)
    head = [f"f = {f:g}" + (f" ({len(by[f])} seeds)" if len(by[f]) < most else "")
            for f in scales]
    print("| figure | " + " | ".join(head) + " | verdict |")
    print("|---|" + "---|" * len(scales) + "---|")
    particles = [f"{number(by[f][0].get('particles')):,.0f}" if by[f] else "-" for f in scales]
    print("| particles | " + " | ".join(particles) + " | |")
    for key, label, scale in FIGURES:
        if not any(key in r for r in rows):
            continue
        vals = {f: [number(r.get(key)) * scale for r in by[f] if number(r.get(key)) is not None]
                for f in scales}
        cells = [fmt(vals[f]) for f in scales]
        verdict = ""
        means = [statistics.mean(vals[f]) for f in scales if vals[f]]
        sds = [statistics.stdev(vals[f]) for f in scales if len(vals[f]) > 1]
        if key not in COST and len(means) == len(scales) and sds:
            spread, sd = max(means) - min(means), max(sds)
            if spread <= 2.0 * sd:
                verdict = f"converged: the means within {spread:.2g} (largest sd {sd:.2g})"
            else:
                d = [b - a for a, b in zip(means, means[1:])]
                mono = all(x >= 0 for x in d) or all(x <= 0 for x in d)
                mean = statistics.mean(means)
                verdict = (f"{means[0]:.3g} to {means[-1]:.3g} from f = {scales[0]:g} to "
                           f"f = {scales[-1]:g}, the means {spread:.2g} apart "
                           f"({100 * spread / abs(mean):.0f} % of their mean; largest sd "
                           f"{sd:.2g}; {'monotonic' if mono else 'not monotonic'})")
        print(f"| {label} | " + " | ".join(cells) + f" | {verdict} |")
    # the first cracks one by one: where and on which face
    print()
    print("| f | seed | first crack (cm) | x (m) | place | face |")
    print("|---|---|---|---|---|---|")
    for f in scales:
        for r in by[f]:
            s = json.load(open(os.path.join(folder, r["folder"], "summary.json")))
            d = s.get("first_crack_displacement_m")
            x = s.get("first_crack_x_m")
            print(f"| {f:g} | {r['seed']} | {'-' if d is None else f'{100 * d:.2f}'} | "
                  f"{'-' if x is None else f'{x:+.2f}'} | {s.get('first_crack_place', '-')} | "
                  f"{s.get('first_crack_face', '-')} |")


# (the first six the study's runs have)
CHART = [("first_crack_displacement_m", "first crack (cm)", 100.0),
         ("load_at_19_cm_kPa", "load at 19 cm (kN/m2)", 1.0),
         ("weight_load_kPa", "load at rest (kN/m2)", 1.0),
         ("final_load_kPa", "load at the end (kN/m2)", 1.0),
         ("crack_depth_ratio", "deepest crack / clay", 1.0),
         ("seal_ligament_m", "seal ligament (cm)", 100.0),
         ("tightness_margin", "tightness margin (x below threshold)", 1.0)]


def chart(folder, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    csv_path = os.path.join(folder, "study.csv")
    rows = list(csv.DictReader(open(csv_path))) if os.path.exists(csv_path) else rows_of_runs(folder)
    rows = [r for r in rows if r["status"] in ("ran", "reused")]
    axis = next(k for k in rows[0] if k.endswith("grain_scale"))
    diam = {}  # each grain scale's clay mean diameter (mm), the mean over its seeds
    for r in rows:
        s = json.load(open(os.path.join(folder, r["folder"], "summary.json")))
        diam.setdefault(float(r[axis]), []).append(1000.0 * s["clay_mean_diameter_m"])
        r["_s"] = s
    for r in rows:
        r["_d"] = statistics.mean(diam[float(r[axis])])
    plate = any("load_at_19_cm_kPa" in r["_s"] for r in rows)
    # (the plate's: its load at 19 cm; the trough's: its load at rest)
    skip = "weight_load_kPa" if plate else "load_at_19_cm_kPa"
    present = [c for c in CHART if c[0] != skip][:6]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    for ax, (key, label, scale) in zip(axes.flat, present):
        groups = {}
        for r in rows:
            v = r["_s"].get(key)
            if isinstance(v, (int, float)):
                groups.setdefault(r["_d"], []).append(scale * v)
        xs = sorted(groups)
        for x in xs:
            ax.plot([x] * len(groups[x]), groups[x], "o", color="0.6", ms=4)
        means = [statistics.mean(groups[x]) for x in xs]
        sds = [statistics.stdev(groups[x]) if len(groups[x]) > 1 else 0.0 for x in xs]
        ax.errorbar(xs, means, yerr=sds, color="tab:blue", marker="s", capsize=4)
        ax.set_xlabel("clay mean diameter (mm)")
        ax.set_title(label)
        ax.grid(alpha=0.3)
    what = "The default bursting test" if plate else "The trough cover"
    fig.suptitle(f"{what} against the grain size (each seed a dot; mean ± sd)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/cap_cover_grain_size")
    if len(sys.argv) > 2:
        chart(sys.argv[1], sys.argv[2])

#!/usr/bin/env python3
"""The table of docs/validation.md, "The centrifuge tests": claydem's barriers beside the
centrifuge tests on compacted clay barriers, from the runs of the validation studies.

    claydem study scenarios/validation/centrifuge_0.6m_dry.toml --out results/validation_dry
    claydem study scenarios/validation/centrifuge_0.6m_water.toml --out results/validation_water
    claydem study scenarios/validation/centrifuge_1.2m.toml --out results/validation_1.2m
    claydem study scenarios/validation/centrifuge_0.6m_seepage.toml --out results/validation_seepage
    python3 docs/scripts/centrifuge_doc.py results/validation_dry results/validation_water \
        results/validation_1.2m [results/validation_seepage] [results/centrifuge_softening] \
        [results/centrifuge_confinement]

Each row is one case over its seeds: mean ± sample standard deviation over the seeds that
reached the figure, their number in brackets when not all did, "none" when none did.
"""
import json
import os
import statistics
import sys

# what the experiments report for each case (thickness m, surcharge kPa, water)
WET = "sealing lost at a distortion of 0.068 (Rajesh & Viswanadham 2010); " \
      "catastrophic breakthrough (Viswanadham & Rajesh 2009)"
EXPERIMENT = {
    (0.6, 12.5, "no"): "-",
    (0.6, 12.5, "hydrostatic"): WET,
    (0.6, 12.5, "seepage"): WET,
    (1.2, 12.5, "no"): "several cracks through the full depth (Viswanadham & Rajesh 2009)",
    (1.2, 25.0, "no"): "cracks suppressed (Viswanadham & Rajesh 2009)",
}


def runs_of(folder):
    out = []
    base = os.path.join(folder, "runs")
    for name in sorted(os.listdir(base)):
        path = os.path.join(base, name, "summary.json")
        if os.path.exists(path):
            out.append(json.load(open(path)))
    return out


def bond_of(s):
    """The clay bond the run was given: "brittle" (the default), "ratio R" (softening) or
    "gain G" (a strength growing with the confinement)."""
    for o in s.get("overrides", []):
        key, _, value = o.partition("=")
        if key.endswith(".softening_ratio") and float(value) > 1.0:
            return f"ratio {float(value):g}"
        if key.endswith(".bond_confinement_gain") and float(value) > 0.0:
            return f"gain {float(value):g}"
    return "brittle"


def case_of(s):
    c = s["cover"]
    clay = [l for l in c["layers"] if l.get("bonded")]
    thickness = round(clay[0]["thickness_m"], 3) if clay else None
    # the water in the cracks: "no", or its pressure ("hydrostatic", "seepage")
    water = s.get("water_pressure", "hydrostatic") if s.get("water_loads_cracks") else "no"
    return (thickness, round(c["surcharge_kPa"], 3), water, bond_of(s))


def stat(runs, key, digits=3, scale=1.0):
    vals = [scale * s[key] for s in runs if isinstance(s.get(key), (int, float))]
    if not vals:
        return "none"
    text = f"{statistics.mean(vals):.{digits}f}"
    if len(vals) > 1:
        text += f" ± {statistics.stdev(vals):.{digits}f}"
    if len(vals) < len(runs):
        text += f" ({len(vals)} of {len(runs)})"
    return text


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    cases = {}
    for folder in sys.argv[1:]:
        for s in runs_of(folder):
            cases.setdefault(case_of(s), []).append(s)
    print("| clay | overburden | water in the cracks | clay bond | base speed (m/s) | seeds "
          "| distortion at the first crack "
          "| at a crack through the clay | at the loss of sealing | deepest crack / clay "
          "| clay bonds broken (tensile, shear) | faces in water (most) "
          "| quasi-static departure % | the experiment |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    order = {"no": 0, "hydrostatic": 1, "seepage": 2}
    for key in sorted(cases, key=lambda k: (k[0], k[1], order[k[2]], k[3])):
        runs = sorted(cases[key], key=lambda s: s["seed"])
        t, q, w, bond = key
        speeds = sorted({s["cover"]["speed_m_per_s"] for s in runs})
        print(f"| {t:g} m | {q:g} kPa | {w} | {bond} | {', '.join(f'{v:g}' for v in speeds)} | "
              f"{', '.join(str(s['seed']) for s in runs)} | "
              f"{stat(runs, 'distortion_at_first_crack')} | "
              f"{stat(runs, 'distortion_at_through_crack')} | "
              f"{stat(runs, 'distortion_at_loss_of_tightness')} | "
              f"{stat(runs, 'crack_depth_ratio', 2)} | "
              f"{stat(runs, 'broken_bonds_tensile', 0)}, {stat(runs, 'broken_bonds_shear', 0)} | "
              f"{stat(runs, 'water_wet_faces_max', 1) if w != 'no' else '-'} | "
              f"{stat(runs, 'quasi_static_error_max', 2, 100.0)} | "
              f"{EXPERIMENT.get(key[:3], '-') if bond == 'brittle' else '-'} |")


if __name__ == "__main__":
    main()

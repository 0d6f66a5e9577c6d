#!/usr/bin/env python3
"""A parametric study of the cap-cover test: runs the scenario for each value of one
parameter -- the plate speed (m/s), the clay or the sand layer thickness (m; the clay
stays on the sand), or the clay's bond
strengths (clay_bond_factor: a_n and a_s of the clay-clay pair times the value; the
clay's Rt and, with law 2, its Rc follow a_n) -- and plots the plate displacement at the
first crack (and the load at the end) against it.
Writes OUT/study.csv, OUT/first_crack.png and one results folder per value.

    PYTHONPATH=build/python /usr/bin/python3 examples/parametric_study.py \\
        --parameter clay_thickness --values 0.3 0.5 0.7 [--scenario scenarios/cap_cover.toml]

The clay thickness is changed by moving the top of the clay's ERDF box and scaling its
particle count in proportion (same disc sizes, same porosity); the plate speed by the lift
stage's plate velocity (its duration is scaled so that the plate still rises as far); the
bond factor multiplies an_N_per_m and as_N_per_m of the [[pair]] of the clay with itself.
"""
import argparse
import csv
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import claydem

HERE = os.path.dirname(os.path.abspath(__file__))


def to_toml(doc):
    """A minimal TOML writer for scenario files (tables, arrays of tables, numbers,
    strings, booleans, lists of those)."""

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        raise TypeError(type(v))

    def is_table_array(v):
        return isinstance(v, list) and v and all(isinstance(x, dict) for x in v)

    out = []

    def table(d, path):
        simple = {k: v for k, v in d.items() if not isinstance(v, dict) and not is_table_array(v)}
        for k, v in simple.items():
            out.append(f"{k} = {value(v)}")
        for k, v in d.items():
            if isinstance(v, dict):
                out.append(f"\n[{path + k}]")
                table(v, path + k + ".")
            elif is_table_array(v):
                for item in v:
                    out.append(f"\n[[{path + k}]]")
                    table(item, path + k + ".")

    table(doc, "")
    return "\n".join(out) + "\n"


def variant(doc, parameter, value):
    doc = tomllib.loads(to_toml(doc))  # a deep copy
    if parameter == "plate_speed":
        lift = doc["cap_cover"].get("lift_stage", "lift")
        stage = next(s for s in doc["stage"] if s["name"] == lift)
        plate = doc["cap_cover"]["plate_wall"]
        ctrl = next(w for w in stage["wall"] if w["name"] == plate)
        v0 = ctrl["velocity_m_per_s"][1]
        ctrl["velocity_m_per_s"] = [0.0, value]
        if "max_time_s" in stage:  # the same lift at the new speed (ramp kept)
            ramp = ctrl.get("ramp_s", 0.0)
            stage["max_time_s"] = ramp + (stage["max_time_s"] - ramp) * v0 / value
    elif parameter == "clay_thickness":
        clay = doc["cap_cover"]["clay_material"]
        layer = next(e for e in doc["erdf"] if e["material"] == clay)
        y0, y1 = layer["box_lo_m"][1], layer["box_hi_m"][1]
        layer["count"] = max(50, round(layer["count"] * value / (y1 - y0)))
        layer["box_hi_m"] = [layer["box_hi_m"][0], y0 + value]
    elif parameter == "sand_thickness":
        sand = doc["cap_cover"]["sand_material"]
        clay = doc["cap_cover"]["clay_material"]
        layer = next(e for e in doc["erdf"] if e["material"] == sand)
        y0, y1 = layer["box_lo_m"][1], layer["box_hi_m"][1]
        layer["count"] = max(50, round(layer["count"] * value / (y1 - y0)))
        layer["box_hi_m"] = [layer["box_hi_m"][0], y0 + value]
        shift = y0 + value - y1  # the clay's box moves up (or down) with the sand's top
        top = next(e for e in doc["erdf"] if e["material"] == clay)
        top["box_lo_m"] = [top["box_lo_m"][0], top["box_lo_m"][1] + shift]
        top["box_hi_m"] = [top["box_hi_m"][0], top["box_hi_m"][1] + shift]
    elif parameter == "clay_bond_factor":
        clay = doc["cap_cover"]["clay_material"]
        pair = next(p for p in doc["pair"] if p["materials"] == [clay, clay])
        for k in ("an_N_per_m", "as_N_per_m"):
            pair[k] = pair[k] * value
    else:
        raise ValueError(parameter)
    doc["title"] = title_of(doc, parameter, value)
    return doc


def title_of(doc, parameter, value):
    """The title of a variant: the geometry it actually runs (its layers' thicknesses from
    their ERDF boxes) and the varied parameter, not the base scenario's title."""
    cc = doc["cap_cover"]
    parts = []
    for role in ("sand_material", "clay_material"):
        if role in cc:
            layer = next((e for e in doc["erdf"] if e["material"] == cc[role]), None)
            if layer:
                parts.append(f"{layer['box_hi_m'][1] - layer['box_lo_m'][1]:.3g} m {cc[role]}")
    return f"cap-cover test, {parameter} = {value:g}: " + ", ".join(parts)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=os.path.join(HERE, "..", "scenarios", "cap_cover_small.toml"))
    ap.add_argument("--parameter",
                    choices=["plate_speed", "clay_thickness", "sand_thickness", "clay_bond_factor"],
                    default="clay_thickness")
    ap.add_argument("--values", type=float, nargs="+", required=True)
    ap.add_argument("--out", default="results/parametric_study")
    ap.add_argument("--threads", type=int, default=0)
    args = ap.parse_args(argv)
    with open(args.scenario, "rb") as f:
        base = tomllib.load(f)
    base_dir = os.path.dirname(os.path.abspath(args.scenario))
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for v in args.values:
        name = f"{args.parameter}_{v:g}"
        try:
            sc = claydem.read_scenario_text(to_toml(variant(base, args.parameter, v)),
                                            name=f"{args.scenario} ({args.parameter} = {v:g})",
                                            base_dir=base_dir)
            s = claydem.run(sc, out=os.path.join(args.out, name), threads=args.threads)
        except (claydem.InputError, claydem.RunError) as e:  # e.g. a porosity out of reach
            print(f"{args.parameter} = {v:g}: not run: {e}", file=sys.stderr)
            rows.append({"value": v, "first_crack_m": None, "final_load_kPa": None,
                         "max_load_kPa": None, "weight_load_kPa": None,
                         "crack_depth_ratio": None, "broken_bonds_tensile": None,
                         "broken_bonds_shear": None, "first_crack_x_m": None,
                         "folder": f"failed: {e}"})
            continue
        rows.append({"value": v, "first_crack_m": s["first_crack_displacement_m"],
                     "final_load_kPa": s["final_load_kPa"], "max_load_kPa": s["max_load_kPa"],
                     "weight_load_kPa": s["weight_load_kPa"],
                     "crack_depth_ratio": s["crack_depth_ratio"],
                     "broken_bonds_tensile": s["broken_bonds_tensile"],
                     "broken_bonds_shear": s["broken_bonds_shear"],
                     "first_crack_x_m": s["first_crack_x_m"], "folder": name})
        print(f"{args.parameter} = {v:g}: first crack {rows[-1]['first_crack_m']}, "
              f"final load {rows[-1]['final_load_kPa']:.1f} kN/m2, weight "
              f"{rows[-1]['weight_load_kPa']:.1f} kN/m2")
    with open(os.path.join(args.out, "study.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]))
        wr.writeheader()
        wr.writerows(rows)
    unit = {"plate_speed": "m/s", "clay_thickness": "m", "sand_thickness": "m",
            "clay_bond_factor": "x a_n, a_s"}[args.parameter]
    fig, ax = plt.subplots(figsize=(6, 4))
    xs = [r["value"] for r in rows if r["first_crack_m"] is not None]
    ax.plot(xs, [100 * r["first_crack_m"] for r in rows if r["first_crack_m"] is not None], "o-",
            label="first crack")
    ax.set_xlabel(f"{args.parameter.replace('_', ' ')} ({unit})")
    ax.set_ylabel("plate displacement at the first crack (cm)")
    ax2 = ax.twinx()
    done = [r for r in rows if r["final_load_kPa"] is not None]
    ax2.plot([r["value"] for r in done], [r["final_load_kPa"] for r in done], "s--", color="C1",
             label="load at the end")
    ax2.set_ylabel("load on the plate at the end (kN/m2)", color="C1")
    ax.set_title("Cap-cover test: first crack against " + args.parameter.replace("_", " "))
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "first_crack.png"), dpi=120)
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])

#!/usr/bin/env python3
"""The tables of docs/cover.md, "Water in the cracks" and "When the clay is bonded", from the
runs of their studies:

    claydem study scenarios/studies/cover_trough_dry.toml
    claydem study scenarios/studies/cover_trough_water.toml
    claydem study scenarios/studies/cover_trough_prebond.toml
    claydem study scenarios/studies/cover_trough_seeds.toml
    claydem study scenarios/studies/cover_plate_softening.toml
    claydem study scenarios/studies/cover_plate_water.toml
    claydem study scenarios/studies/cover_plate_prebond.toml
    python3 docs/scripts/cover_doc.py results

Each figure is the mean ± sample standard deviation over the seeds that reached it, their
number in brackets when not all did, "none" when none did (centrifuge_doc.py's).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from centrifuge_doc import runs_of, stat  # noqa: E402  (each run's summary.json; mean ± sd)


def clay_thickness(s):
    return round(next(l for l in s["cover"]["layers"] if l.get("bonded"))["thickness_m"], 3)


def water_table(base):
    print("| case | distortion at first crack | at through crack | at loss of sealing "
          "| deepest crack | broken (tensile) | (shear) | faces in water | water force N/m "
          "| qs % |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    cases = [("dry", runs_of(os.path.join(base, "cover_trough_dry")))]
    water = runs_of(os.path.join(base, "cover_trough_water"))
    for head in sorted({s["water_head_m"] for s in water}):
        cases.append((f"water, head {head:g} m", [s for s in water if s["water_head_m"] == head]))
    for name, runs in cases:
        wet = "water_wet_faces_max" in runs[0]
        print(f"| {name} | {stat(runs, 'distortion_at_first_crack', 4)} | "
              f"{stat(runs, 'distortion_at_through_crack', 4)} | "
              f"{stat(runs, 'distortion_at_loss_of_tightness', 4)} | "
              f"{stat(runs, 'crack_depth_ratio', 2)} | {stat(runs, 'broken_bonds_tensile', 0)} | "
              f"{stat(runs, 'broken_bonds_shear', 0)} | "
              f"{stat(runs, 'water_wet_faces_max', 1) if wet else '-'} | "
              f"{stat(runs, 'water_force_max_N_per_m', 0) if wet else '-'} | "
              f"{stat(runs, 'quasi_static_error_max', 2, 100.0)} |")


def prebond_table(base):
    pre = runs_of(os.path.join(base, "cover_trough_prebond"))
    seeds = [s for s in runs_of(os.path.join(base, "cover_trough_seeds"))
             if clay_thickness(s) == 0.5]
    print("| surcharge | distortion at the first crack, bonded before settling "
          "| the same, bonded at the movement | deepest crack / clay, before / at the movement "
          "| clay bonds broken, before / at the movement |")
    print("|---|---|---|---|---|")
    for q in sorted({s["cover"]["surcharge_kPa"] for s in pre}):
        a = [s for s in pre if s["cover"]["surcharge_kPa"] == q]
        b = [s for s in seeds if s["cover"]["surcharge_kPa"] == q]
        print(f"| {q:g} kPa | {stat(a, 'distortion_at_first_crack')} | "
              f"{stat(b, 'distortion_at_first_crack')} | "
              f"{stat(a, 'crack_depth_ratio', 2)} / {stat(b, 'crack_depth_ratio', 2)} | "
              f"{stat(a, 'broken_bonds_tensile', 0)} / {stat(b, 'broken_bonds_tensile', 0)} |")


def plate_table(base):
    """The reduced bursting test dry (the brittle runs of the softening study), with water at
    the seepage's pressure, and bonded before settling."""
    soft = runs_of(os.path.join(base, "cover_plate_softening"))
    dry = [s for s in soft
           if not any(o.startswith("pair.0.softening_ratio=") and float(o.split("=")[1]) != 1.0
                      for o in s.get("overrides", []))]
    water = runs_of(os.path.join(base, "cover_plate_water"))
    cases = [("dry (the default)", dry)]
    for head in sorted({s["water_head_m"] for s in water}):
        cases.append((f"{head:g} m of water, at the seepage's pressure",
                      [s for s in water if s["water_head_m"] == head]))
    cases.append(("bonded before settling", runs_of(os.path.join(base, "cover_plate_prebond"))))
    print("| case | first crack (cm) | largest load (kN/m2) at (cm) | end load (kN/m2) "
          "| deepest crack / clay | clay bonds broken (tensile, shear) "
          "| faces in water (most), from-to of the clay's depth | water's work J/m |")
    print("|---|---|---|---|---|---|---|---|")
    for name, runs in cases:
        wet = "water_wet_faces_max" in runs[0]
        depth = (f"{stat(runs, 'water_wet_faces_max', 1)}, "
                 f"{stat(runs, 'water_wet_depth_ratio_min', 2)} - "
                 f"{stat(runs, 'water_wet_depth_ratio_max', 2)}") if wet else "-"
        print(f"| {name} | {stat(runs, 'first_crack_displacement_m', 2, 100.0)} | "
              f"{stat(runs, 'max_load_kPa', 1)} at "
              f"{stat(runs, 'displacement_at_max_load_m', 1, 100.0)} | "
              f"{stat(runs, 'final_load_kPa', 1)} | {stat(runs, 'crack_depth_ratio', 2)} | "
              f"{stat(runs, 'broken_bonds_tensile', 1)}, {stat(runs, 'broken_bonds_shear', 0)} | "
              f"{depth} | {stat(runs, 'water_work_J', 1) if wet else '-'} |")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    water_table(sys.argv[1])
    print()
    prebond_table(sys.argv[1])
    print()
    plate_table(sys.argv[1])


if __name__ == "__main__":
    main()

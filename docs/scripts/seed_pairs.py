#!/usr/bin/python3
"""Pair-by-pair comparison of two sets of cap-cover runs over the same seeds.

    /usr/bin/python3 docs/scripts/seed_pairs.py DIR_A DIR_B

DIR_A and DIR_B hold seed<N>/summary.json folders, as docs/scripts/cap_cover_seeds.sh writes them,
for two variants of one scenario (a timestep, say: RUN_ARGS="--set
simulation.timestep_safety=0.4" bash docs/scripts/cap_cover_seeds.sh DIR_B $(seq 1 16)). Since the
seed fixes the ERDF samples (the generation keeps its own timestep), a seed's two runs start
from the same sample and their difference is the variant's effect plus that run's chaos; the
mean over the seeds present in both folders, with its standard error and t, says whether the
variant moves a figure. Prints a Markdown table: B minus A for each headline figure.
"""
import json
import math
import os
import statistics
import sys

FIGURES = [("first crack (cm)", "first_crack_displacement_m", 100.0),
           ("load at 25 cm (kN/m2)", "final_load_kPa", 1.0),
           ("max load (kN/m2)", "max_load_kPa", 1.0),
           ("weight on the plate (kN/m2)", "weight_load_kPa", 1.0),
           ("tensile bond failures", "broken_bonds_tensile", 1.0)]

# two-sided 95 % quantiles of Student's t, by degrees of freedom (larger: 1.96)
T975 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26,
        10: 2.23, 11: 2.20, 12: 2.18, 13: 2.16, 14: 2.14, 15: 2.13, 16: 2.12, 17: 2.11,
        18: 2.10, 19: 2.09, 20: 2.09, 25: 2.06, 30: 2.04}


def t975(df):
    keys = [k for k in sorted(T975) if k <= df]
    return T975[keys[-1]] if df <= 30 else 1.96


def seeds(folder):
    out = {}
    for name in os.listdir(folder):
        p = os.path.join(folder, name, "summary.json")
        if name.startswith("seed") and name[4:].isdigit() and os.path.exists(p):
            out[int(name[4:])] = json.load(open(p))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = (seeds(d) for d in sys.argv[1:])
    common = sorted(set(a) & set(b))
    if len(common) < 2:
        sys.exit(f"fewer than two seeds in both {sys.argv[1]} and {sys.argv[2]}: {common}")
    n = len(common)
    print(f"{n} seeds in both: {' '.join(map(str, common))}")
    print()
    print("| figure | mean (sd) A | mean (sd) B | B minus A: mean +- standard error | t | 95 % interval |")
    print("|---|---|---|---|---|---|")
    for name, key, scale in FIGURES:
        pairs = [(a[s].get(key), b[s].get(key)) for s in common]
        pairs = [(x * scale, y * scale) for x, y in pairs if x is not None and y is not None]
        if len(pairs) < 2:
            print(f"| {name} | - | - | fewer than two pairs | | |")
            continue
        xa, xb = [p[0] for p in pairs], [p[1] for p in pairs]
        d = [y - x for x, y in pairs]
        m, sd = statistics.mean(d), statistics.stdev(d)
        se = sd / math.sqrt(len(d))
        t = m / se if se > 0 else float("nan")
        h = t975(len(d) - 1) * se
        print(f"| {name} | {statistics.mean(xa):.2f} ({statistics.stdev(xa):.2f}) | "
              f"{statistics.mean(xb):.2f} ({statistics.stdev(xb):.2f}) | {m:+.2f} +- {se:.2f} | "
              f"{t:+.1f} | {m - h:+.2f} to {m + h:+.2f} |")


if __name__ == "__main__":
    main()

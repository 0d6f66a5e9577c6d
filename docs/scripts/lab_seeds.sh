#!/usr/bin/env bash
# A laboratory scenario on several samples (seeds): every seed's E, Rc, strain at peak,
# Rt (direct and Brazilian, where the scenario has the test) and Rc / Rt, their mean ± sd
# (n - 1) and the largest deviation from a target, as a Markdown table and
# OUTDIR/lab_seeds.csv. Two runs at a time, one thread each; a seed whose
# OUTDIR/seedN/summary.json exists is not run again.
# Usage: bash docs/scripts/lab_seeds.sh SCENARIO OUTDIR SEED...
#   bash docs/scripts/lab_seeds.sh scenarios/paper/clay_table1.toml results/clay_table1_seeds 1 2 3 4 5 6 7 8 9 10
set -euo pipefail
cd "$(dirname "$0")/../.."
scen=$1 out=$2
shift 2
mkdir -p "$out"
for s in "$@"; do
  [ -f "$out/seed$s/summary.json" ] ||
    echo "./build/claydem run $scen --seed $s --threads 1 --quiet --out $out/seed$s > $out/seed$s.log 2>&1 || echo 'seed $s failed: $out/seed$s.log'"
done | xargs -r -P 2 -I{} bash -c "{}"
/usr/bin/python3 - "$out" "$@" <<'PY'
import json, os, statistics, sys
out, seeds = sys.argv[1], sys.argv[2:]
S = {s: json.load(open(f"{out}/seed{s}/summary.json")) for s in seeds
     if os.path.exists(f"{out}/seed{s}/summary.json")}
keys = [("E (MPa)", "young_modulus_MPa", 1, 3.0), ("Rc (kPa)", "peak_stress_kPa", 1, 170.0),
        ("strain at peak (%)", "strain_at_peak", 100, None),
        ("Rt direct (kPa)", "tensile_strength_kPa", 1, 10.0),
        ("Rt Brazilian (kPa)", "brazilian_tensile_strength_kPa", 1, 10.0)]
rows = []
for label, k, scale, target in keys:
    v = [S[s][k] * scale for s in S if isinstance(S[s].get(k), (int, float))]
    if v and not (k == "tensile_strength_kPa" and all(
            S[s].get(k) == S[s].get("brazilian_tensile_strength_kPa") for s in S)):
        rows.append((label, v, target))
if all(isinstance(S[s].get("peak_stress_kPa"), (int, float)) and
       isinstance(S[s].get("tensile_strength_kPa"), (int, float)) for s in S) and S:
    rows.append(("Rc / Rt (direct)", [S[s]["peak_stress_kPa"] / S[s]["tensile_strength_kPa"] for s in S], 17.0))
print(f"seeds {' '.join(S)} ({len(S)} samples)\n")
print("| figure | target | mean ± sd | sd / mean | largest deviation | seeds within 5 % | each seed |")
print("|---|---|---|---|---|---|---|")
with open(f"{out}/lab_seeds.csv", "w") as f:
    f.write("figure,seed,value\n")
    for label, v, t in rows:
        for s, x in zip(S, v):
            f.write(f"{label},{s},{x!r}\n")
        m = statistics.mean(v)
        sd = statistics.stdev(v) if len(v) > 1 else 0.0
        dev = f"{100 * max(v, key=lambda x: abs(x - t)) / t - 100:+.1f} %" if t else "-"
        within = f"{sum(abs(x - t) <= 0.05 * t for x in v)} of {len(v)}" if t else "-"
        print(f"| {label} | {t if t else '-'} | {m:.4g} ± {sd:.3g} | {100 * sd / m:.1f} % | {dev} | "
              f"{within} | {', '.join(f'{x:.4g}' for x in v)} |")
PY

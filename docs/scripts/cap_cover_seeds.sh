#!/usr/bin/env bash
# The cap-cover test (scenarios/cap_cover.toml, or $SCENARIO) for several seeds, and a
# Markdown table of the headline figures against the paper and the field, with mean and
# spread. A seed whose OUTDIR/seedN/summary.json exists is not run again.
# Usage: [SCENARIO=FILE] [RUN_ARGS="--set KEY=VALUE ..."] bash docs/scripts/cap_cover_seeds.sh
#        [OUTDIR] [SEED ...]   (seeds 1 2 3; RUN_ARGS go to every `claydem run`, e.g.
#        RUN_ARGS="--set simulation.timestep_safety=0.4 --threads 1" for a timestep study)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/cap_cover_seeds}
shift || true
seeds=${*:-1 2 3}
mkdir -p "$out"
for s in $seeds; do
  # shellcheck disable=SC2086  # (RUN_ARGS: words on purpose)
  [ -f "$out/seed$s/summary.json" ] || ./build/claydem run "${SCENARIO:-scenarios/cap_cover.toml}" \
    --seed "$s" --out "$out/seed$s" --quiet ${RUN_ARGS:-}
done
python3 - "$out" $seeds <<'PY'
# Up to three seeds: every seed's value; more: the first three, then mean ± sd and range
# over all. Standard deviations are sample ones (n - 1).
import json, statistics, sys
out, seeds = sys.argv[1], sys.argv[2:]
S = [json.load(open(f"{out}/seed{s}/summary.json")) for s in seeds]
wide = len(S) > 3
def row(name, key, scale, unit, paper, field):
    vals = [s[key] for s in S]
    f = (lambda x: f"{x:.0f}") if unit == "count" else (lambda x: f"{x:.2f}")
    shown = vals[:3] if wide else vals
    txt = " / ".join("none" if v is None else f(v * scale) for v in shown)
    num = [v * scale for v in vals if v is not None]
    ms = f"{f(statistics.mean(num))} ± {f(statistics.stdev(num))}" if len(num) > 1 else "-"
    if wide:
        none = len(vals) - len(num)
        rng = (f"{f(min(num))} - {f(max(num))}" + (f" ({none} none)" if none else "")) if num else "none"
        print(f"| {name} ({unit}) | {txt} | {ms} | {rng} | {paper} | {field} |")
    else:
        print(f"| {name} ({unit}) | {txt} | {ms} | {paper} | {field} |")
if wide:
    print(f"| figure | seeds {' / '.join(seeds[:3])} | {len(S)} seeds: mean ± sd | {len(S)} seeds: range | paper DEM | field |")
    print("|---|---|---|---|---|---|")
else:
    print(f"| figure | seeds {', '.join(seeds)} | mean ± sd | paper DEM | field |")
    print("|---|---|---|---|---|")
row("first crack, plate displacement", "first_crack_displacement_m", 100, "cm", "1.7", "2")
row("first isolated bond failure", "first_failure_displacement_m", 100, "cm", "-", "-")
row("weight on the plate before the lift", "weight_load_kPa", 1, "kN/m2", "-", "-")
row("load at 25 cm", "final_load_kPa", 1, "kN/m2", "~40 (at 19 cm)", "42")
row("max load", "max_load_kPa", 1, "kN/m2", "-", "-")
row("displacement at max load", "displacement_at_max_load_m", 100, "cm", "-", "-")
row("deepest crack / clay thickness", "crack_depth_ratio", 1, "-", "-", "-")
row("crack through the clay at", "through_crack_displacement_m", 100, "cm", "-", "-")
row("broken bonds, tensile", "broken_bonds_tensile", 1, "count", "-", "-")
row("broken bonds, shear", "broken_bonds_shear", 1, "count", "-", "-")
row("bonds held at the shear limit at least once", "bonds_yielded_in_shear", 1, "count", "-", "-")
row("broken bonds in the sand", "broken_bonds_in_sand", 1, "count", "0", "no crack")
row("wall time", "wall_time_s", 1, "s", "-", "-")
PY

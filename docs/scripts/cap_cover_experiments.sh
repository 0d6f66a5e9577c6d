#!/usr/bin/env bash
# Controlled experiments on the reduced bursting test lifted 25 cm (docs/cap_cover.md, "What
# moves the first crack to the axis"): each changes one thing of scenarios/cover_plate_small.toml
# (the plate's corners eased, the plate replaced by a cosine dome, the plate's speed) and runs
# seeds 1, 101 and 202; a table of the like-for-like figures at the end.
#   bash docs/scripts/cap_cover_experiments.sh [OUT_DIR] [BUILD_DIR]   (default results/cap_cover_experiments, build)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/cap_cover_experiments}
bin=${2:-build}/claydem
mkdir -p "$out"
lift="--set cover.movement_m=0.25 --set cap_cover.frame_every_m=0.0"
declare -A exp=(
  [rigid_plate]="scenarios/cover_plate_small.toml $lift"
  [eased_edges]="scenarios/cover_heave_small.toml --set cap_cover.frame_every_m=0.0 --set cover.profile=\"plateau\" --set cover.edge_ramp_m=0.25"
  [dome]="scenarios/cover_heave_small.toml --set cap_cover.frame_every_m=0.0"
  [slow_plate]="scenarios/cover_plate_small.toml $lift --set cover.speed_m_per_s=0.02"
)
jobs=()
for name in rigid_plate eased_edges dome slow_plate; do
  for seed in 1 101 202; do
    dir="$out/${name}_seed$seed"
    [ -f "$dir/summary.json" ] && continue  # done before
    # shellcheck disable=SC2086
    "$bin" run ${exp[$name]} --seed "$seed" --threads 1 --quiet --out "$dir" &
    jobs+=($!)
    if [ "${#jobs[@]}" -ge "$(nproc)" ]; then wait "${jobs[0]}"; jobs=("${jobs[@]:1}"); fi
  done
done
wait
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
rows = [("first crack (cm)", lambda s: 100 * s["first_crack_displacement_m"] if s.get("first_crack_displacement_m") is not None else None),
        ("first crack x (m)", lambda s: s.get("first_crack_x_m")),
        ("load at 19 cm (kN/m2)", lambda s: s.get("load_at_19_cm_kPa")),
        ("load at 25 cm (kN/m2)", lambda s: s.get("final_load_kPa")),
        ("max load (kN/m2)", lambda s: s.get("max_load_kPa")),
        ("weight (kN/m2)", lambda s: s.get("weight_load_kPa")),
        ("cracks (axial, edge, beyond)", lambda s: "(%d, %d, %d)" % (s["cracks_axial"], s["cracks_at_plate_edges"], s["cracks_beyond_plate"])),
        ("broken bonds in the sand", lambda s: s.get("broken_bonds_in_sand"))]
names = ["rigid_plate", "eased_edges", "dome", "slow_plate"]
print("| figure | " + " | ".join(n.replace("_", " ") + " (seeds 1 / 101 / 202)" for n in names) + " |")
print("|---|" + "---|" * len(names))
for label, f in rows:
    cells = []
    for n in names:
        vals = []
        for seed in (1, 101, 202):
            with open(os.path.join(out, f"{n}_seed{seed}", "summary.json")) as fh:
                v = f(json.load(fh))
            vals.append("-" if v is None else v if isinstance(v, str) else ("%.2f" % v if isinstance(v, float) else str(v)))
        cells.append(" / ".join(vals))
    print(f"| {label} | " + " | ".join(cells) + " |")
PY

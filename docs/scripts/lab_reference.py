#!/usr/bin/env python3
"""Regenerates tests/data/lab/reference.json: runs the reduced lab scenarios of
tests/data/lab/ and stores their macro figures with the bands the integration test
(tests/integration/lab_test.cpp) allows around them. Run after a deliberate change of the
physics and say why in the commit:  python3 docs/scripts/lab_reference.py [build/claydem]"""
import json, os, subprocess, sys, tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
claydem = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build", "claydem")
# figure -> (relative band, absolute floor): the change a refactoring, another compiler
# (another order of floating-point sums) or a minor model fix may bring to a sample of a
# few hundred particles; beyond it the physics changed and the reference must be
# regenerated deliberately.
BANDS = {
    "young_modulus_MPa": (0.10, 0.0),
    "poisson_ratio": (0.0, 0.08),
    "peak_stress_kPa": (0.15, 0.0),
    "tensile_strength_kPa": (0.15, 0.0),
    "brazilian_tensile_strength_kPa": (0.15, 0.0),
    "friction_angle_deg": (0.0, 3.0),
    "cohesion_kPa": (0.30, 5.0),
}
ref = {}
for name in ("clay_small", "sand_small", "clay_small_brazilian"):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, name)
        subprocess.run([claydem, "run", os.path.join(root, "tests/data/lab", name + ".toml"),
                        "--quiet", "--threads", "2", "--out", out], check=True)
        s = json.load(open(os.path.join(out, "summary.json")))
    ref[name] = {}
    for k, (rel, floor) in BANDS.items():
        if k in s:
            v = s[k]
            ref[name][k] = {"value": round(v, 6), "band": round(max(rel * abs(v), floor), 6)}
path = os.path.join(root, "tests/data/lab/reference.json")
with open(path + ".tmp", "w") as f:
    json.dump(ref, f, indent=2)
    f.write("\n")
os.replace(path + ".tmp", path)
print(json.dumps(ref, indent=2))

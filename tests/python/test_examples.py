"""The examples of examples/ and the Python code of docs/python.md run and produce their
files (the parametric study on the reduced cap cover, two clay thicknesses)."""
import csv
import os
import re
import subprocess
import sys


def test_lab_example(tmp_path):
    import lab_test

    s = lab_test.main(["--out", str(tmp_path)])
    assert s["young_modulus_MPa"] > 0 and s["tensile_strength_kPa"] > 0
    assert (tmp_path / "lab_curves.png").stat().st_size > 10000


def test_parametric_study_example(tmp_path):
    import parametric_study

    rows = parametric_study.main(["--parameter", "clay_thickness", "--values", "0.4", "0.5",
                                  "--out", str(tmp_path), "--threads", "2"])
    assert [r["value"] for r in rows] == [0.4, 0.5]
    with open(tmp_path / "study.csv") as f:
        table = list(csv.DictReader(f))
    assert len(table) == 2
    # a thicker layer weighs more on the plate
    assert rows[1]["weight_load_kPa"] > rows[0]["weight_load_kPa"]
    assert all(r["first_crack_m"] is not None for r in rows)
    assert (tmp_path / "first_crack.png").stat().st_size > 10000
    assert (tmp_path / "clay_thickness_0.5" / "summary.json").exists()


def test_plate_speed_variant_keeps_the_lift():
    import parametric_study
    import tomllib

    src = os.environ.get("CLAYDEM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
    with open(os.path.join(src, "scenarios", "cap_cover_small.toml"), "rb") as f:
        base = tomllib.load(f)
    v = parametric_study.variant(base, "plate_speed", 0.1)
    lift = next(s for s in v["stage"] if s["name"] == "lift")
    ctrl = next(w for w in lift["wall"] if w["name"] == "plate")
    assert ctrl["velocity_m_per_s"] == [0.0, 0.1]
    b = next(s for s in base["stage"] if s["name"] == "lift")
    ramp = ctrl.get("ramp_s", 0.0)
    v0 = next(w for w in b["wall"] if w["name"] == "plate")["velocity_m_per_s"][1]
    assert abs((lift["max_time_s"] - ramp) * 0.1 - (b["max_time_s"] - ramp) * v0) < 1e-12


def test_sand_thickness_and_bond_factor_variants():
    import parametric_study
    import tomllib

    src = os.environ.get("CLAYDEM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
    with open(os.path.join(src, "scenarios", "cap_cover_small.toml"), "rb") as f:
        base = tomllib.load(f)
    erdf = {e["material"]: e for e in base["erdf"]}
    v = {e["material"]: e for e in parametric_study.variant(base, "sand_thickness", 0.6)["erdf"]}
    # the sand's box reaches 0.6 m with twice the clusters, the clay sits on it as thick as before
    assert v["sand"]["box_hi_m"][1] == erdf["sand"]["box_lo_m"][1] + 0.6
    assert v["sand"]["count"] == round(erdf["sand"]["count"] * 0.6 / 0.3)
    assert v["clay"]["box_lo_m"][1] == v["sand"]["box_hi_m"][1]
    assert abs((v["clay"]["box_hi_m"][1] - v["clay"]["box_lo_m"][1]) -
               (erdf["clay"]["box_hi_m"][1] - erdf["clay"]["box_lo_m"][1])) < 1e-12
    assert v["clay"]["count"] == erdf["clay"]["count"]
    # a variant's title states the geometry it runs, not the base scenario's
    title = parametric_study.variant(base, "sand_thickness", 0.6)["title"]
    assert "0.6 m sand" in title and "0.5 m clay" in title and "0.3 m sand" not in title
    w = parametric_study.variant(base, "clay_bond_factor", 2.0)
    pair = next(p for p in w["pair"] if p["materials"] == ["clay", "clay"])
    old = next(p for p in base["pair"] if p["materials"] == ["clay", "clay"])
    assert pair["an_N_per_m"] == 2.0 * old["an_N_per_m"]
    assert pair["as_N_per_m"] == 2.0 * old["as_N_per_m"]


def test_python_code_in_docs_runs(src, tmp_path):
    with open(os.path.join(src, "docs", "python.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert blocks, "docs/python.md has python examples"
    for k, code in enumerate(blocks):
        script = tmp_path / f"block{k}.py"
        script.write_text(code)
        env = dict(os.environ, CLAYDEM_SOURCE_DIR=src)
        r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, f"block {k} of docs/python.md:\n{code}\n{r.stderr}"

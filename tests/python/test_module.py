"""The claydem Python module: scenarios, whole runs, a model stepped stage by stage, numpy
views without copies, a loading loop driven from Python, results read back."""
import os

import numpy as np
import pytest

import claydem


def demo(src):
    return claydem.read_scenario(os.path.join(src, "scenarios", "demo.toml"))


def test_read_scenario_and_input_errors(src):
    sc = demo(src)
    assert sc.stages == ["settle", "lift"]
    assert sc.materials == ["clay", "steel"]
    assert not sc.is_lab
    with pytest.raises(claydem.InputError) as e:
        claydem.read_scenario(os.path.join(src, "tests", "data", "bad", "negative_density.toml"))
    assert "negative_density.toml:" in str(e.value) and "density_kg_per_m3" in str(e.value)
    with pytest.raises(claydem.InputError):
        claydem.read_scenario_text("[[material]]\nname = 1\n")


def test_overrides_as_a_dict_or_as_command_line_strings(src):
    path = os.path.join(src, "scenarios", "demo.toml")
    sc = claydem.read_scenario(path, overrides={"simulation.timestep_safety": 0.3,
                                                "stage.lift.max_time_s": 0.5,
                                                "title": 'a "quoted" title',
                                                "simulation.gravity_m_per_s2": [0.0, -9.0]})
    # the title given, and the keys the overrides changed (a varied scenario says what it is)
    assert sc.timestep_safety == 0.3 and sc.title == (
        'a "quoted" title (with simulation.timestep_safety=0.3, stage.lift.max_time_s=0.5, '
        'simulation.gravity_m_per_s2=[0.0, -9.0])')
    assert sc.overrides == ["simulation.timestep_safety=0.3", "stage.lift.max_time_s=0.5",
                            'title="a \\"quoted\\" title"', "simulation.gravity_m_per_s2=[0.0, -9.0]"]
    sc2 = claydem.read_scenario(path, overrides=["simulation.timestep_safety=0.3"])
    assert sc2.timestep_safety == 0.3 and sc2.overrides == ["simulation.timestep_safety=0.3"]
    assert demo(src).timestep_safety == 0.2 and demo(src).overrides == []
    with pytest.raises(claydem.InputError) as e:
        claydem.read_scenario(path, overrides={"simulation.timestep_safety": 2.0})
    assert "--set simulation.timestep_safety=2.0" in str(e.value) and "allowed (0, 1]" in str(e.value)
    with pytest.raises(claydem.InputError) as e:
        claydem.read_scenario(path, overrides={"stage.lift.max_time_s": None})
    assert "give a bool, int, float, str" in str(e.value)
    text = open(path).read()
    sc3 = claydem.read_scenario_text(text, "demo.toml", os.path.join(src, "scenarios"),
                                     overrides={"material.clay.mu": 0.3})
    assert sc3.overrides == ["material.clay.mu=0.3"]


def test_stages_from_python_give_the_same_bits_as_the_command(src, tmp_path):
    sc = demo(src)
    model = claydem.Model(sc)
    assert model.run_stage("settle") == "unbalanced_ratio"
    assert model.run_stage("lift") == "max_time"
    summary = claydem.run(sc, out=str(tmp_path / "run"), threads=2)
    assert summary["state_hash"] == str(model.state_hash())
    assert summary["broken_bonds_tensile"] == model.broken_bonds() > 0
    ev = model.events()
    assert len(ev["mode"]) == model.broken_bonds()
    assert set(ev["mode"]) == {"tensile"}
    # results read back
    h = claydem.read_csv(str(tmp_path / "run" / "history.csv"))
    assert h["step"].dtype == np.float64 and len(h["step"]) > 10
    assert h["stage"][0] == "settle" and h["stage"][-1] == "lift"
    e = claydem.read_csv(str(tmp_path / "run" / "events.csv"))
    assert len(e["step"]) == model.broken_bonds()


def test_particle_arrays_are_live_views(src):
    model = claydem.Model(demo(src))
    p = model.particles()
    assert len(p["x"]) == 600
    assert np.shares_memory(p["x"], model.particles()["x"])
    model.run_stage("settle")  # thousands of steps, neighbour rebuilds, reordering
    q = model.particles()
    assert np.shares_memory(p["x"], q["x"]), "the view stays on the live storage"
    assert sorted(p["id"]) == list(range(600))
    assert np.all(p["r"] > 0)
    # writing into a view changes the model: every disc thrown upwards at 1 m/s
    p["vy"][:] = 1.0
    model.step(1)
    assert model.energies()["kinetic"] > 1.0
    assert np.all(p["vy"] > 0.5)
    # identities and memberships cannot be written
    for key in ("id", "material", "cluster"):
        with pytest.raises(ValueError):
            p[key][0] = 7


def test_contacts_and_walls(src):
    model = claydem.Model(demo(src))
    model.run_stage("settle")
    bonds = model.start_stage("lift")
    assert bonds > 0
    c = model.contacts()
    assert c["bonded"].sum() == bonds == model.bonds_intact()
    assert np.all(c["id_i"] != c["id_j"])
    touching = c["touching"]
    assert np.all(c["fn"][touching] != 0.0)
    walls = {w["name"]: w for w in model.walls()}
    assert "plate" in walls and walls["plate"]["force"][1] < 0.0  # the beam rests on it
    # a plain model: no moment, no flat joint
    assert np.all(c["moment"] == 0.0) and np.all(c["bonded_elements"] == -1)


def test_contacts_carry_the_extended_laws_state(src):
    path = os.path.join(src, "scenarios", "demo.toml")
    sc = claydem.read_scenario(path, overrides={"pair.0.bond_model": "flat_joint",
                                                "pair.0.flat_joint_elements": 4,
                                                "pair.0.rolling_friction": 0.5})
    model = claydem.Model(sc)
    model.run_stage("settle")
    bonds = model.start_stage("lift")
    model.step(200)
    c = model.contacts()
    assert bonds > 0 and c["bonded"].sum() > 0
    joints = c["bonded_elements"] >= 0
    # every bonded pair is a flat joint with its elements, and carries a moment
    assert np.all(joints[c["bonded"]])
    assert np.all(c["bonded_elements"][c["bonded"]] >= 1)
    assert np.all(c["bonded_elements"] <= 4)
    assert np.any(c["moment"][c["bonded"]] != 0.0)


def test_a_loading_loop_in_python(tmp_path):
    import custom_loading

    rows = custom_loading.main(["--out", str(tmp_path), "--lift", "0.01"])
    assert (tmp_path / "custom_loading.png").stat().st_size > 10000
    assert len(rows) > 20
    lifts = [r[1] for r in rows]
    top = lifts.index(max(lifts))
    assert max(lifts) >= 0.01 and lifts[-1] <= 0.0  # up, then back down
    # the plate carries more while it lifts the beam than once it has come back down
    assert max(r[2] for r in rows[:top + 1]) > rows[-1][2]


def test_callback_steers_and_stops_a_stage(src):
    model = claydem.Model(demo(src))
    seen = []

    def cb(m, n):
        seen.append(n)
        return n >= 500  # stop the stage early

    assert model.run_stage("settle", cb, every=100) == "callback"
    assert seen == [100, 200, 300, 400, 500]
    assert model.step_count == 500


def test_barrier_flow_matches_the_cubic_law_for_a_through_crack():
    import numpy as np
    import claydem

    a, W, H, k = 1e-4, 6.0, 0.5, 1e-9
    crack = {"x": np.array([0.01]), "y": np.array([0.55]), "tx": np.array([0.0]),
             "ty": np.array([1.0]), "length": np.array([H]), "aperture": np.array([a])}
    r = claydem.barrier_flow((-3.0, 0.3, 3.0, 0.8), 240, 20, k, crack, (-1.0, 1.0))
    expected = k + claydem.cubic_law_transmissivity(a) / W
    assert abs(r["k_eq"] - expected) < 0.05 * expected
    assert r["head"].shape == (20, 240)
    intact = claydem.barrier_flow((-3.0, 0.3, 3.0, 0.8), 240, 20, k, {k_: np.array([]) for k_ in crack})
    assert abs(intact["k_eq"] - k) < 0.01 * k
    assert intact["seal"]["length"] == 0.5 and intact["seal"]["k_eq_without"] is None


def test_barrier_flow_follows_an_inclined_crack_on_any_grid():
    # a 45-degree through-crack of 0.1 mm on a 2.4 m x 0.36 m layer: k + T sin(theta) / W,
    # the closed form of a channel of length H / sin(theta), on two grids
    import math
    import numpy as np
    import claydem

    a, W, H, k, t = 1e-4, 2.4, 0.36, 1e-9, math.radians(45.0)
    crack = {"x": np.array([0.0137]), "y": np.array([0.18]), "tx": np.array([math.cos(t)]),
             "ty": np.array([math.sin(t)]), "length": np.array([1.02 * H / math.sin(t)]),
             "aperture": np.array([a])}
    expected = k + claydem.cubic_law_transmissivity(a) * math.sin(t) / W
    got = [claydem.barrier_flow((-1.2, 0.0, 1.2, 0.36), nx, ny, k, crack)["k_eq"]
           for nx, ny in ((48, 8), (96, 16))]
    for g in got:
        assert abs(g - expected) < 0.05 * expected
    assert abs(got[1] - got[0]) < 0.05 * got[0]
    # under 0.9 m of silty sand the leak leaves the base, less than with a drained face
    sand = claydem.barrier_flow((-1.2, 0.0, 1.2, 0.36), 96, 16, k, crack, below_thickness=0.9,
                                k_below=1e-5)
    assert sand["head"].shape == (16 + 40, 96)
    assert 0.3 * got[1] < sand["k_eq"] < got[1]
    assert sand["seal"]["cracked_through"]
    assert claydem.hydraulic_aperture(1e-2) == 43e-6


def test_a_cover_scenario_is_generated_and_read_back(src):
    sc = claydem.read_scenario(os.path.join(src, "scenarios", "cover_trough_small.toml"),
                               overrides={"cover.layer.clay.thickness_m": 0.6})
    assert sc.stages == ["settle", "settlement"]
    assert len(sc.walls) == 45 and sc.walls[1] == "trough_000"
    c = sc.cover
    assert c["mode"] == "trough" and c["movement_width_m"] == 2.0
    assert [l["name"] for l in c["layers"]] == ["sand", "clay", "topsoil"]
    clay = c["layers"][1]
    assert clay["barrier"] and clay["bonded"] and clay["thickness_m"] == 0.6
    assert abs(c["layers"][2]["bottom_m"] - 0.9) < 1e-12
    assert "cover.layer.clay.thickness_m=0.6" in sc.title  # a varied scenario says so
    assert demo(src).cover is None


def test_one_run_of_a_study(src, tmp_path):
    st = claydem.read_study(os.path.join(src, "tests", "data", "study", "demo_grid.toml"))
    assert len(st["points"]) >= 2
    p = st["points"][1]
    sc = claydem.read_scenario(st["scenario"], seed=st["seeds"][0], overrides=p["overrides"])
    s = claydem.run(sc, str(tmp_path / "one"), threads=1)
    assert s["overrides"] == p["overrides"]
    assert p["values"] == {"stage.settle.max_steps": 600, "stage.lift.max_steps": 400}
    assert p["overrides"] == ["stage.settle.max_steps=600", "stage.lift.max_steps=400"]
    with pytest.raises(claydem.InputError):
        claydem.read_study(os.path.join(src, "tests", "data", "study", "bad", "no_axis.toml"))


def test_a_stage_from_python_has_the_energy_check(src):
    """Model.run_stage runs the command's energy-balance check: a timestep three times the
    stable one is stopped early, naming the energy created, as `claydem run` does."""
    path = os.path.join(src, "tests", "data", "bad", "blowup_large_timestep.toml")
    model = claydem.Model(claydem.read_scenario(path))
    with pytest.raises(claydem.RunError) as e:
        model.run_stage("s")
    assert "energy is created" in str(e.value) and "stable estimate" in str(e.value)
    assert model.step_count < 2000


def test_a_cover_is_built_in_python_by_the_readers_own_builder(src):
    path = os.path.join(src, "scenarios", "cover_trough_small.toml")
    sc = claydem.read_scenario(path)
    c = sc.cover_spec()
    assert isinstance(c, claydem.Cover) and c.mode == "trough"
    assert [l.name for l in c.layers] == ["sand", "clay", "topsoil"]
    # built again unchanged: the same samples, walls and stages as the file's, bit for bit
    same = claydem.build_cover(sc, c)
    assert same.walls == sc.walls and same.stages == sc.stages
    assert claydem.Model(same).state_hash() == claydem.Model(sc).state_hash()
    # a thicker clay built in Python is the file with that --set
    c.layer("clay").thickness_m = 0.6
    built = claydem.build_cover(sc, c)
    read = claydem.read_scenario(path, overrides={"cover.layer.clay.thickness_m": 0.6})
    assert claydem.Model(built).state_hash() == claydem.Model(read).state_hash()
    assert abs(built.cover["layers"][2]["bottom_m"] - 0.9) < 1e-12
    assert built.cover["layers"][1]["particles"] == read.cover["layers"][1]["particles"]
    assert sc.cover["layers"][1]["thickness_m"] != 0.6  # the base scenario is not changed
    # a surcharge adds its ballast once, however often the cover is built
    c.surcharge_kPa = 12.5
    twice = claydem.build_cover(claydem.build_cover(sc, c), c)
    assert twice.materials == sc.materials + ["ballast"]
    # bad values are refused as the reader refuses them: the key, the value, the range
    with pytest.raises(claydem.InputError, match="allowed values"):
        c.mode = "sideways"
    thin = sc.cover_spec()
    thin.layer("clay").thickness_m = 0.01
    with pytest.raises(claydem.InputError, match=r"cover.layer\[1\].thickness_m = 0.01: thinner"):
        claydem.build_cover(sc, thin)
    even = sc.cover_spec()
    even.segments = 40
    with pytest.raises(claydem.InputError, match="cover.segments = 40: must be odd"):
        claydem.build_cover(sc, even)
    with pytest.raises(claydem.InputError, match="needs a cover scenario"):
        claydem.build_cover(demo(src), c)
    assert demo(src).cover_spec() is None


def test_every_vector_path_gives_the_same_bits(src):
    hashes = set()
    for path in ("scalar", "avx2", "auto"):
        ran = claydem.set_vector_path(path)
        assert ran in ("scalar", "avx2", "avx512")
        if path == "scalar":
            assert ran == "scalar"
        model = claydem.Model(demo(src))
        model.run_stage("settle")
        hashes.add(model.state_hash())
    assert len(hashes) == 1
    with pytest.raises(claydem.InputError, match="allowed auto, scalar, avx2, avx512"):
        claydem.set_vector_path("sse2")


@pytest.mark.parametrize("pressure", ["hydrostatic", "seepage"])
def test_water_in_the_cracks_moves_a_python_model_as_it_moves_the_command(src, tmp_path,
                                                                           pressure):
    over = {"water.head_m": 0.3, "water.load_cracks": True, "water.pressure": pressure,
            "cap_cover.frame_every_m": 0.0}
    sc = claydem.read_scenario(os.path.join(src, "scenarios", "cover_plate_small.toml"),
                               overrides=over)
    summary = claydem.run(sc, out=str(tmp_path / "run"), threads=2)
    assert summary["water_work_J"] > 0.0, "the water did push on the cracks"
    assert summary["water_pressure"] == pressure
    model = claydem.Model(sc)
    for stage in sc.stages:
        model.run_stage(stage)
    assert str(model.state_hash()) == summary["state_hash"]
    assert model.energies()["applied_work"] == summary["energies_J"]["applied_work"]

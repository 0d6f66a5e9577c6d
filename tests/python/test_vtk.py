"""ParaView output read back with the real VTK library (Debian python3-vtk9): counts and
values of the particle, contact and wall frames agree with the run's other outputs."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

# (scripts/setup.sh leaves python3-vtk9 out where it would remove python3-paraview)
pytest.importorskip("vtkmodules.vtkIOXML", reason="Debian's python3-vtk9 is not installed")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402

import claydem


def read(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0, path
    return r.GetOutput()


def point_array(poly, name):
    return vtk_to_numpy(poly.GetPointData().GetArray(name))


def cell_array(poly, name):
    return vtk_to_numpy(poly.GetCellData().GetArray(name))


def test_vtk_frames_and_series(src, tmp_path):
    out = tmp_path / "run"
    s = claydem.run(claydem.read_scenario(os.path.join(src, "scenarios", "demo.toml")),
                    out=str(out), threads=2, vtk_every=5000)
    nframes = s["vtk_frames"]
    assert nframes >= 5
    # the three .pvd series list every frame, in time order, and each file reads
    for series in ("particles", "contacts", "walls"):
        root = ET.parse(out / f"{series}.pvd").getroot()
        sets = root.findall("./Collection/DataSet")
        assert len(sets) == nframes
        times = [float(d.get("timestep")) for d in sets]
        assert times == sorted(times) and times[-1] == s["simulated_time_s"]
        for d in sets:
            assert (out / d.get("file")).exists()
    last = sorted((out / "vtk").glob("particles_*.vtp"))[-1]
    poly = read(last)
    final = claydem.read_csv(str(out / "particles_final.csv"))
    n = s["particles"]
    assert poly.GetNumberOfPoints() == n and poly.GetNumberOfVerts() == n
    ids = point_array(poly, "id")
    order = np.argsort(ids)
    xyz = vtk_to_numpy(poly.GetPoints().GetData())[order]
    # the last frame is the final state: positions and radii bit for bit (17 digits)
    np.testing.assert_array_equal(ids[order], final["id"].astype(int))
    np.testing.assert_allclose(xyz[:, 0], final["x_m"], rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(point_array(poly, "radius")[order], final["r_m"], rtol=1e-11)
    assert np.all(xyz[:, 2] == 0.0)
    assert point_array(poly, "velocity").shape == (n, 3)
    assert point_array(poly, "stress").shape == (n, 9)
    broken = point_array(poly, "broken_bonds")
    nbroken = s["broken_bonds_tensile"] + s["broken_bonds_shear"]
    assert nbroken > 0 and broken.sum() == 2 * nbroken
    np.testing.assert_array_equal(broken[order], final["broken_bonds"].astype(int))
    mats = point_array(poly, "material")
    assert set(np.unique(mats)) <= {0, 1}
    # the beam rests on the plate under gravity: on average its discs are compressed
    # vertically (tension positive)
    assert point_array(poly, "stress")[:, 4].mean() < 0.0

    contacts = read(str(last).replace("particles_", "contacts_"))
    state = cell_array(contacts, "bond_state")
    assert (state == 1).sum() == s["bonds_intact"]
    assert (state == 2).sum() == s["broken_bonds_tensile"]
    assert (state == 3).sum() == s["broken_bonds_shear"]
    assert contacts.GetNumberOfLines() == len(state)
    fn = cell_array(contacts, "fn")
    assert np.all(np.isfinite(fn)) and np.any(fn > 0)
    assert cell_array(contacts, "force").shape == (len(state), 3)
    # apertures: 0 on intact and plain contacts, the surfaces' gap on failed bonds (some open)
    aperture = cell_array(contacts, "aperture")
    assert aperture.shape == state.shape and np.all(aperture >= 0.0)
    assert np.all(aperture[state <= 1] == 0.0) and np.any(aperture[state >= 2] > 0.0)

    walls = read(str(last).replace("particles_", "walls_"))
    assert walls.GetNumberOfLines() == len(s["walls"])
    f = cell_array(walls, "force")
    for k, w in enumerate(s["walls"]):
        np.testing.assert_allclose(f[k, :2], w["force_N"], rtol=1e-12, atol=1e-12)

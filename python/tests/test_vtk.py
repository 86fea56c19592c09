"""The VTK files for ParaView, read back with VTK's own reader (Debian's python3-vtk9) and checked against the
legacy files of the same run and the module's arrays."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from conftest import TFC3, TFC3_DYNAMIC, hdi

import hdisim

vtk = pytest.importorskip("vtkmodules.all")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_vtr(path):
    """(x, y, {name: (ny, nx) array}, time) of a .vtr, by VTK's XML reader."""
    r = vtk.vtkXMLRectilinearGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    nx, ny, nz = g.GetDimensions()
    assert nz == 1
    x, y = vtk_to_numpy(g.GetXCoordinates()), vtk_to_numpy(g.GetYCoordinates())
    pd = g.GetPointData()
    fields = {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)).reshape(ny, nx) for k in range(pd.GetNumberOfArrays())}
    t = g.GetFieldData().GetArray("TimeValue")
    return x, y, fields, (vtk_to_numpy(t)[0] if t is not None else None)


def faces_to_nodes(a, axis):
    """Face values (between nodes along `axis`) averaged onto the nodes, an edge node taking its one face."""
    a = np.moveaxis(a, axis, -1)
    n = np.empty(a.shape[:-1] + (a.shape[-1] + 1,))
    n[..., 0], n[..., -1] = a[..., 0], a[..., -1]
    n[..., 1:-1] = 0.5 * (a[..., 1:] + a[..., :-1])
    return np.moveaxis(n, -1, axis)


@pytest.fixture(scope="module")
def steady(tmp_path_factory):
    """tfc3 with the shear files (output_shear = 1) and the VTK files, by the module (fields kept)."""
    out = str(tmp_path_factory.mktemp("vtk") / "fly")
    case = hdisim.read_case(TFC3)
    case.run.output_shear = 1
    return out, hdisim.fly(case, out=out, vtk=True)["runs"][0]


def test_fly_vtk_holds_the_pressure_spacing_and_grid_of_the_legacy_files(steady):
    out, run = steady
    x, y, f, t = read_vtr(os.path.join(out, "fields01.vtr"))
    L = 0.85e-3  # tfc3's length: x01.dat / y01.dat hold the nodes over it
    np.testing.assert_allclose(x / L, np.loadtxt(os.path.join(out, "x01.dat")), rtol=5e-15, atol=1e-16)
    np.testing.assert_allclose(y / L, np.loadtxt(os.path.join(out, "y01.dat")), rtol=5e-15, atol=1e-16)
    assert t == 1.0  # the run number, ParaView's time of the run
    press = np.loadtxt(os.path.join(out, "press01.dat"))  # (p - pa) / pa, 15 significant digits
    pa = run["fields"]["ambient_pressure_Pa"]
    assert np.all(np.abs(f["gauge_pressure_Pa"] / pa - press) <= 5e-15 * np.abs(press) + 1e-15)
    assert np.all(np.abs(f["pressure_Pa"] / pa - 1 - press) <= 5e-15 * np.abs(press) + 1e-15)
    with open(os.path.join(out, "FHSpacingGrid01.dat")) as fh:  # spacing [nm], 12 significant digits
        h = np.array([float(line[36:54]) for line in fh]).reshape(f["spacing_m"].shape)
    np.testing.assert_allclose(f["spacing_m"] * 1e9, h, rtol=1e-11)
    # geom.dat holds minus the surface offset (of the last run's grid, run 1's here), 15 significant digits
    np.testing.assert_allclose(-f["surface_offset_m"], np.loadtxt(os.path.join(out, "geom.dat")), rtol=5e-15,
                               atol=1e-22)
    # no contact model in tfc3: cprss01.dat / imf01.dat are zeros, and so are the VTK fields
    assert not f["contact_pressure_Pa"].any() and not np.loadtxt(os.path.join(out, "cprss01.dat")).any()
    assert not f["imf_pressure_Pa"].any()


def test_fly_vtk_shear_is_the_shear_files_averaged_to_the_nodes(steady):
    out, _ = steady
    _, _, f, _ = read_vtr(os.path.join(out, "fields01.vtr"))
    atm = 101325.0  # the shear files' unit; E23.15 values
    sx = np.loadtxt(os.path.join(out, "CShearX01.dat")) + np.loadtxt(os.path.join(out, "PShearX01.dat"))
    sy = np.loadtxt(os.path.join(out, "CShearY01.dat")) + np.loadtxt(os.path.join(out, "PShearY01.dat"))
    # the sum of two 15-digit values, averaged: a few units of the 15th digit of the larger part
    scale = np.abs(f["shear_x_Pa"]).max()
    np.testing.assert_allclose(f["shear_x_Pa"], faces_to_nodes(sx, axis=1) * atm, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(f["shear_y_Pa"], faces_to_nodes(sy, axis=0) * atm, rtol=0, atol=1e-13 * scale)


def test_fly_vtk_values_are_the_module_arrays_bit_for_bit(steady, scratch):
    out, run = steady
    _, _, f, _ = read_vtr(os.path.join(out, "fields01.vtr"))
    for key in ("pressure_Pa", "spacing_m", "shear_x_Pa", "shear_y_Pa", "contact_pressure_Pa"):
        assert np.array_equal(f[key], run["fields"][key]), key
    # the module's own writer gives the same file content
    path = os.path.join(scratch, "again.vtr")
    hdisim.write_run_vtk(path, run)
    x2, y2, f2, t2 = read_vtr(path)
    assert t2 == 1.0 and np.array_equal(x2, run["fields"]["x_m"]) and np.array_equal(y2, run["fields"]["y_m"])
    for key in f:
        assert np.array_equal(f2[key], f[key]), key
    pvd = ET.parse(os.path.join(out, "fields.pvd")).getroot()
    assert [(d.get("timestep"), d.get("file")) for d in pvd.iter("DataSet")] == [("1", "fields01.vtr")]


def test_dynamic_vtk_is_a_pvd_series_of_the_snapshots(scratch):
    out = os.path.join(scratch, "dyn")
    hdi("dynamic", TFC3_DYNAMIC, "--grid", "33", "--end-time", "2e-6", "--vtk", "5", "--out", out)
    pvd = ET.parse(os.path.join(out, "dynamic.pvd")).getroot()
    steps = [(float(d.get("timestep")), d.get("file")) for d in pvd.iter("DataSet")]
    assert [f for _, f in steps] == [f"vtk/dynamic{k:06d}.vtr" for k in (0, 5, 10, 15, 20)]
    fh = np.loadtxt(os.path.join(out, "fhhist.dat"))  # a row per step of 1e-7 s
    for (t, name), k in zip(steps, (0, 5, 10, 15, 20)):
        x, y, f, tv = read_vtr(os.path.join(out, name))
        assert tv == t
        assert t == pytest.approx(fh[k, 0], rel=1e-9, abs=1e-20)  # fhhist.dat's E17.9
        assert f["pressure_Pa"].shape == (33, 33) == f["spacing_m"].shape
        np.testing.assert_array_equal(f["gauge_pressure_Pa"], f["pressure_Pa"] - f["pressure_Pa"][0, 0])
    # the last snapshot is the run's last pressure, p2.dat (P = p / pa, 11 significant digits)
    p2 = np.loadtxt(os.path.join(out, "p2.dat"))
    _, _, f, _ = read_vtr(os.path.join(out, steps[-1][1]))
    np.testing.assert_allclose(f["pressure_Pa"] / f["pressure_Pa"][0, 0], p2, rtol=1e-10)
    # and the module's snapshots of the same run are the VTK files' values bit for bit
    r = hdisim.dynamic(TFC3_DYNAMIC, out=os.path.join(scratch, "py"), grid_nodes=33, end_time=2e-6,
                       snapshot_every=5)
    for s, (_, name) in zip(r["snapshots"], steps):
        _, _, f, _ = read_vtr(os.path.join(out, name))
        assert np.array_equal(f["pressure_Pa"], s["pressure_Pa"]) and np.array_equal(f["spacing_m"], s["spacing_m"])

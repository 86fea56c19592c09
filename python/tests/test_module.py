"""The hdisim module against the hdi command on tfc3, the shapes and units of its arrays, changed parameters and
interrupted runs."""
import csv
import json
import os
import shutil
import signal
import threading

import numpy as np
import pytest

from conftest import REFERENCE, TFC3, TFC3_DYNAMIC, hdi

import hdisim


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def tfc3_both(tmp_path_factory):
    """tfc3 as shipped (193 x 193, adapted once, stiffness, isave) solved by hdi fly and by the module."""
    base = tmp_path_factory.mktemp("tfc3")
    cli, py = str(base / "cli"), str(base / "py")
    hdi("fly", TFC3, "--out", cli)
    seen = []
    result = hdisim.fly(hdisim.read_case(TFC3), out=py, progress=lambda run, runs: seen.append((run["run"], runs)))
    return cli, py, result, seen


def test_the_module_gives_the_cli_numbers_to_the_last_digit_on_tfc3(tfc3_both):
    cli, py, result, _ = tfc3_both
    row = csv_rows(os.path.join(cli, "result.csv"))[0]
    run = result["runs"][0]
    compared = 0
    for key, text in row.items():
        if key in ("seconds", "status", "case", "models", "error_note") or key not in run:
            continue
        value = run[key]
        if text == "":
            assert value is None or (isinstance(value, float) and not np.isfinite(value)), key
            continue
        # result.csv prints 9 significant digits ({:.9g}; the residual 3): the module's double must print the same
        assert f"{value:{'.3g' if key == 'residual' else '.9g'}}" == text or (isinstance(value, int) and str(value) == text), (key, value, text)
        compared += 1
    assert compared >= 50
    assert run["status"] == row["status"] and run["case"] == row["case"]
    # the legacy files the module's job wrote are the command's, byte for byte
    # (result.dat ends with the run's provenance, whose command line and times differ by nature: compared up to it)
    def without_provenance(data, name):
        if name != "result.dat":
            return data
        cut = data.find(b"provenance (also in provenance.json):")
        assert cut > 0, "result.dat has no provenance block"
        return data[:cut]
    for name in ("result.dat", "press01.dat", "FHSpacingGrid01.dat", "x01.dat", "geom.dat"):
        with open(os.path.join(cli, name), "rb") as a, open(os.path.join(py, name), "rb") as b:
            assert without_provenance(a.read(), name) == without_provenance(b.read(), name), name


def test_the_fields_are_those_of_the_legacy_files(tfc3_both):
    cli, _, result, _ = tfc3_both
    run = result["runs"][0]
    f = run["fields"]
    pa = f["ambient_pressure_Pa"]
    # press01.dat holds (p - pa) / pa in E23.15 (15 significant digits)
    press = np.loadtxt(os.path.join(cli, "press01.dat"))
    # half a unit of the 15th digit, plus the round-off of (P pa - pa) / pa near zero
    tol = 5e-15 * np.abs(press) + 1e-15
    assert np.all(np.abs(f["gauge_pressure_Pa"] / pa - press) <= tol)
    assert np.all(np.abs(f["pressure_Pa"] / pa - 1.0 - press) <= tol)
    # FHSpacingGrid01.dat: spacing [nm] in G18.12 (12 significant digits), x fastest
    with open(os.path.join(cli, "FHSpacingGrid01.dat")) as fh:
        h = np.array([float(line[36:54]) for line in fh])
    np.testing.assert_allclose(f["spacing_m"].ravel() * 1e9, h, rtol=1e-11)
    # x01.dat / y01.dat: the run's nodes over the slider length (E23.15: half a unit of the 15th digit)
    L = hdisim.geometry(os.path.join(TFC3, "rail.dat"), nx=3, ny=3)["length_m"]
    np.testing.assert_allclose(f["x_m"] / L, np.loadtxt(os.path.join(cli, "x01.dat")), rtol=5e-15, atol=1e-16)
    np.testing.assert_allclose(f["y_m"] / L, np.loadtxt(os.path.join(cli, "y01.dat")), rtol=5e-15, atol=1e-16)


def test_arrays_have_the_grid_shapes_and_si_units(tfc3_both):
    _, _, result, seen = tfc3_both
    assert seen == [(1, 1)]  # progress once per run, with the job's number of runs
    run = result["runs"][0]
    f = run["fields"]
    nx, ny = len(f["x_m"]), len(f["y_m"])
    assert (nx, ny) == (run["grid_nx"], run["grid_ny"]) == (193, 193)
    for key in ("pressure_Pa", "gauge_pressure_Pa", "spacing_m", "surface_offset_m", "contact_pressure_Pa",
                "imf_pressure_Pa", "shear_x_Pa", "shear_y_Pa"):
        assert f[key].shape == (ny, nx), key
    assert f["couette_shear_x_Pa"].shape == (ny, nx - 1) and f["couette_shear_y_Pa"].shape == (ny - 1, nx)
    # tfc3's slider is 0.85 x 0.70 mm (its rail.dat, examples/tfc3-dynamic/README.md): the grid spans it in metres
    assert f["x_m"][0] == 0 and f["x_m"][-1] == pytest.approx(0.85e-3, rel=1e-12)
    assert f["y_m"][0] == 0 and f["y_m"][-1] == pytest.approx(0.70e-3, rel=1e-12)
    # the edges are at ambient pressure (the Reynolds equation's boundary condition), in Pa
    pa = f["ambient_pressure_Pa"]
    assert pa == 101325.0
    for edge in (f["pressure_Pa"][:, 0], f["pressure_Pa"][:, -1], f["pressure_Pa"][0], f["pressure_Pa"][-1]):
        np.testing.assert_allclose(edge, pa, rtol=1e-14)
    # the gauge pressure integrated over the nodes' control volumes (dual cells between midpoints) is the force
    ex = np.concatenate([[f["x_m"][0]], 0.5 * (f["x_m"][1:] + f["x_m"][:-1]), [f["x_m"][-1]]])
    ey = np.concatenate([[f["y_m"][0]], 0.5 * (f["y_m"][1:] + f["y_m"][:-1]), [f["y_m"][-1]]])
    area = np.outer(np.diff(ey), np.diff(ex))
    # same rule, summed in another order: round-off of 37249 terms of both signs against a net 8e-3 N
    assert (f["gauge_pressure_Pa"] * area).sum() == pytest.approx(run["force_N"], rel=1e-11)
    assert run["force_pos_N"] == pytest.approx((np.maximum(f["gauge_pressure_Pa"], 0) * area).sum(), rel=1e-11)
    # the smallest node spacing is no smaller than the exact minimum over the slider, and close to it
    assert f["spacing_m"].min() >= run["min_fh_m"] * (1 - 1e-12)
    assert 1e-9 < run["hm_m"] < 1e-8 and 1e-5 < run["pitch_rad"] < 1e-3
    # the 3 x 3 stiffness in SI: rows force [N], torques [N m]; columns per m, per rad, per rad (result.csv's)
    K = run["stiffness_SI"]
    assert K.shape == (3, 3) and K[0, 0] == run["k_force_hm_N_per_m"] and K[2, 1] == run["k_rtorque_pitch_Nm_per_rad"]


def test_the_geometry_job_gives_the_slider_of_rail_dat():
    g = hdisim.geometry(os.path.join(TFC3, "rail.dat"), nx=65, ny=33)
    # 0.85 x 0.70 x 0.23 mm (examples/tfc3-dynamic/README.md)
    assert (g["length_m"], g["width_m"], g["thickness_m"]) == pytest.approx((0.85e-3, 0.70e-3, 0.23e-3), rel=1e-12)
    assert g["surface_offset_m"].shape == (33, 65) and len(g["x_m"]) == 65 and len(g["y_m"]) == 33
    assert len(g["points_of_interest"]) == 4 and len(g["rails"]) > 0
    assert all(r["vertices_m"].shape[1] == 2 for r in g["rails"])


def test_a_changed_parameter_changes_the_run_and_a_bad_one_names_its_field(scratch):
    case = hdisim.read_case(TFC3)
    case.run.iadpt = 0
    case.run.istiff = 0
    case.run.isave = 0
    case.run.nx = case.run.ny = 65
    light = hdisim.fly(case, out=os.path.join(scratch, "light"), fields=False)["runs"][0]
    case.run.f0 *= 1.5
    heavy = hdisim.fly(case, out=os.path.join(scratch, "heavy"), fields=False)["runs"][0]
    # 1.5 times the load: the air bearing must carry more, which it does closer to the disk (its stiffness
    # dF/d(-hm) is positive)
    assert light["ok"] and heavy["ok"]
    assert heavy["total_force_N"] == pytest.approx(1.5 * light["total_force_N"], rel=1e-3)
    assert heavy["hm_m"] < light["hm_m"]
    assert "fields" not in heavy
    case.run.f0 = -1.0
    with pytest.raises(hdisim.InputError, match="f0"):
        hdisim.fly(case, out=os.path.join(scratch, "bad"))


def test_the_dynamic_history_is_the_cli_history(scratch):
    cli, py = os.path.join(scratch, "cli"), os.path.join(scratch, "py")
    hdi("dynamic", TFC3_DYNAMIC, "--grid", "33", "--end-time", "2e-6", "--out", cli)
    r = hdisim.dynamic(TFC3_DYNAMIC, out=py, grid_nodes=33, end_time=2e-6, snapshot_every=10)
    assert r["status"] == "completed" and r["steps"] == 20
    h = r["history"]
    # a row at step 0 and after every step of dt = 1e-7 s (dynamics.def)
    assert len(h["time_s"]) == 21 and all(len(v) == 21 for v in h.values())
    np.testing.assert_allclose(np.diff(h["time_s"]), 1e-7, rtol=1e-9)
    with open(os.path.join(cli, "fhhist.dat")) as a, open(os.path.join(py, "fhhist.dat")) as b:
        assert a.read() == b.read()
    # dynamic.csv prints 17 significant digits: the arrays are its columns exactly
    rows = csv_rows(os.path.join(cli, "dynamic.csv"))
    for key in ("time_s", "hm_m", "pitch_rad", "roll_rad", "z_m", "vz_m_per_s", "force_N"):
        assert [float(x[key]) for x in rows] == list(h[key]), key
    # snapshots at steps 0, 10, 20: (ny, nx) fields; the pressure at the end is p2.dat's (P = p / pa, E10)
    assert [s["step"] for s in r["snapshots"]] == [0, 10, 20]
    last = r["snapshots"][-1]
    assert last["pressure_Pa"].shape == (33, 33) == last["spacing_m"].shape
    p2 = np.loadtxt(os.path.join(cli, "p2.dat"))
    np.testing.assert_allclose(last["pressure_Pa"] / r["ambient_pressure_Pa"], p2, rtol=1e-10)
    assert r["final_state"]["hm_m"] == h["hm_m"][-1]


def test_ctrl_c_stops_a_dynamic_run_between_steps_and_python_gets_its_handler_back(scratch):
    def on_progress(p):
        if p["step"] == 3:  # Ctrl-C, as the terminal sends it, while the job runs
            os.kill(os.getpid(), signal.SIGINT)
    with pytest.raises(hdisim.Interrupted) as e:
        hdisim.dynamic(TFC3_DYNAMIC, out=scratch, grid_nodes=33, end_time=2e-6, progress=on_progress)
    assert "SIGINT" in e.value.message and "step 3 of 20" in e.value.message
    assert isinstance(e.value, KeyboardInterrupt)
    assert list(e.value.partial["history"]["step"]) == [0, 1, 2, 3]
    with open(os.path.join(scratch, "dynamic.json")) as f:
        assert json.load(f)["status"] == "interrupted"
    assert len(np.loadtxt(os.path.join(scratch, "fhhist.dat"))) == 4
    # Python's own handler is back: the next Ctrl-C is a KeyboardInterrupt as usual
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_progress_callback_that_raises_stops_the_run_with_its_exception(scratch):
    def on_progress(p):
        if p["step"] == 2:
            raise ValueError("enough")
    with pytest.raises(ValueError, match="enough"):
        hdisim.dynamic(TFC3_DYNAMIC, out=scratch, grid_nodes=33, end_time=2e-6, progress=on_progress)
    assert len(np.loadtxt(os.path.join(scratch, "fhhist.dat"))) == 3  # steps 0, 1, 2


def test_interrupt_from_another_thread_keeps_the_finished_fly_runs(scratch):
    # the reference's multi case: 2 radii, each with the base and 4 sensitivity cases: 10 runs (on 65 x 65 here)
    folder = os.path.join(scratch, "case")
    os.makedirs(folder)
    shutil.copy(os.path.join(REFERENCE, "multi", "run.dat"), folder)
    shutil.copy(os.path.join(TFC3, "rail.dat"), folder)
    case = hdisim.read_case(folder)
    case.run.nx = case.run.ny = 65

    def on_run(run, runs):  # after the first run: another thread asks the job to stop
        assert runs == 10
        if run["run"] == 1:
            t = threading.Thread(target=hdisim.interrupt)
            t.start()
            t.join()
    with pytest.raises(hdisim.Interrupted) as e:
        hdisim.fly(case, out=os.path.join(scratch, "out"), progress=on_run)
    runs = e.value.partial["runs"]
    assert [r["run"] for r in runs] == [1] and runs[0]["ok"]
    with open(os.path.join(scratch, "out", "result.json")) as f:
        assert "interrupted" in json.load(f)
    assert len(csv_rows(os.path.join(scratch, "out", "result.csv"))) == 1

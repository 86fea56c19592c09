"""Every plot script on the reference's sample files (tfc3 reference-output, gzipped) and on hdisim's own outputs,
through the package and through `hdi plot`; and the legacy readers they rest on."""
import os

import matplotlib.image
import numpy as np
import pytest

from conftest import REFERENCE, TFC3, TFC3_DYNAMIC, hdi

import hdisim
from hdisim import legacy, plots


DPI = 40  # small pictures: what is tested is that each plot is made, not its looks (docs/plots.md)


def check_pictures(files, names):
    """A PNG and a PDF per plot, the PNG a real picture (not blank), the PDF a PDF."""
    assert sorted(os.path.basename(f) for f in files) == sorted(f"{n}.{e}" for n in names for e in ("png", "pdf"))
    for f in files:
        if f.endswith(".png"):
            img = matplotlib.image.imread(f)
            assert img.shape[0] >= 160 and img.shape[1] >= 200, f
            assert img[..., :3].std() > 0.05, f  # something drawn
        else:
            with open(f, "rb") as fh:
                assert fh.read(5) == b"%PDF-", f


@pytest.fixture(scope="module")
def ours(tmp_path_factory):
    """hdi fly on tfc3 (isave = 1, istiff = 1: every steady file) and hdi dynamic on tfc3-dynamic."""
    base = tmp_path_factory.mktemp("ours")
    fly, dyn = str(base / "fly"), str(base / "dyn")
    hdi("fly", TFC3, "--out", fly)
    hdi("dynamic", TFC3_DYNAMIC, "--grid", "33", "--end-time", "5e-6", "--from-steady", "--out", dyn)
    return fly, dyn


def test_the_legacy_readers_read_the_reference_files():
    single = os.path.join(REFERENCE, "single")
    runs = legacy.read_result(single)
    # the attitude and stiffness the reference printed (reference-output/README.md, result.dat)
    assert len(runs) == 1
    assert (runs[0]["hm_nm"], runs[0]["pitch_urad"], runs[0]["roll_urad"]) == (6.8717950, 117.28074, -2.1747707)
    assert runs[0]["stiffness"][0, 0] == 0.403746 and runs[0]["stiffness"][2, 2] == 0.205111e-1
    assert [p[2] for p in runs[0]["poi"]] == [2.83886, 3.34731, 3.87237, 33.9925]
    assert runs[0]["min_nm"] == 2.33257 and runs[0]["forces_g"]["positive"] == 3.13684
    p = legacy.read_pressure(single)
    assert p["gauge_over_pa"].shape == (193, 193) == (len(p["y_over_L"]), len(p["x_over_L"]))
    s = legacy.read_spacing(single)
    # its smallest node spacing is result.dat's MIN. HEIGHT (the reference's minimum is over its nodes)
    assert s["spacing_nm"].min() == pytest.approx(runs[0]["min_nm"], abs=5e-6)
    multi = legacy.read_result(os.path.join(REFERENCE, "multi"))
    # both radii of the base case, then of each sensitivity case (minus first), the stiffness for the base only
    assert [r["sensitivity"] for r in multi] == [0, 0, -1, -1, 1, 1, -4, -4, 4, 4]
    assert [r["radius_no"] for r in multi] == [1, 2] * 5
    assert [r["stiffness"] is not None for r in multi] == [True, True] + [False] * 8


@pytest.mark.parametrize("name", plots.STEADY)
def test_each_steady_plot_draws_the_reference_files(name, scratch):
    check_pictures(plots.plot(name, os.path.join(REFERENCE, "single"), scratch, dpi=DPI), [name])


def test_hdi_plot_all_draws_every_steady_plot_from_our_files(ours, scratch):
    p = hdi("plot", "all", ours[0], "--out", scratch, "--dpi", str(DPI))
    assert plots.available(ours[0]) == plots.STEADY
    check_pictures([os.path.join(scratch, f) for f in os.listdir(scratch)], plots.STEADY)
    assert p.stdout.count("wrote ") == 2 * len(plots.STEADY)


@pytest.mark.parametrize("name", plots.DYNAMIC)
def test_each_dynamic_plot_draws_our_files(name, ours, scratch):
    check_pictures(plots.plot(name, ours[1], scratch, dpi=DPI, point=2), [name])


def test_the_multi_run_reference_draws_both_stiffness_matrices_and_the_second_pressure(scratch):
    multi = os.path.join(REFERENCE, "multi")  # result.dat, press01.dat, press02.dat only
    assert plots.available(multi) == ["pressure", "stiffness"]
    check_pictures(plots.plot("stiffness", multi, scratch, dpi=DPI), ["stiffness"])
    # no grid file there: the pressure map is drawn over node numbers
    check_pictures(plots.plot("pressure", multi, scratch, dpi=DPI, run=2), ["pressure"])


def test_hdi_plot_refuses_an_unknown_plot_and_a_folder_without_its_files(ours, scratch):
    bad = hdi("plot", "p4d", ours[1], check=False)
    assert bad.returncode == 1 and "unknown plot 'p4d'" in bad.stderr
    missing = hdi("plot", "history", os.path.join(REFERENCE, "single"), "--out", scratch, check=False)
    assert missing.returncode == 1 and "hpoint.dat" in missing.stderr

"""The reference's MATLAB post-processing plots in matplotlib, from the legacy output files (the reference's own
files as well as hdisim's; gzipped files are read too). Each plot writes <what>.png and <what>.pdf.

Steady solver (a folder of `hdi fly` / CML Air output):
  grid      the grid lines of a run (xNN.dat / yNN.dat) and the node spacing along x and y
  pressure  p3d: the pressure (p - pa) / pa of a run (pressNN.dat) as a surface and as a map
  spacing   the spacing map of a run (FHSpacingGridNN.dat), log colour scale, the minimum marked
  rail2d    the rails: geom.dat's recess levels as a map, with rail.dat's outlines and points of interest when
            rail.dat is in the folder or its parent
  rail3d    the air bearing surface of geom.dat in 3-D
  stiffness the stiffness matrices of result.dat (base cases), in its units
Dynamic simulator (a folder of `hdi dynamic` / CML Dyn 4.21 output):
  history   the spacing history of a point of interest (hpoint.dat; MATLAB's history(n))
  fly4p     the spacing at points 1-4, pitch and roll (hpoint.dat, fhhist.dat)
  force1g   the air bearing force and its positive and negative parts in grams (load.dat)
  force1n   the same in newtons
  pressur1  the pressure at the end of the run (p2.dat) as a surface and a map

Use: python3 -m hdisim.plots <what> <folder> [--out DIR] [--run N] [--point N], or hdi plot <what> <folder>.
"""
from __future__ import annotations

import os
from typing import Callable, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors  # noqa: E402

from .. import legacy  # noqa: E402

STEADY = ["grid", "pressure", "spacing", "rail2d", "rail3d", "stiffness"]
DYNAMIC = ["history", "fly4p", "force1g", "force1n", "pressur1"]
ALIASES = {"p3d": "pressure"}


class PlotError(Exception):
    """A plot that cannot be made from the folder's files (a file missing, a bad size)."""


_dpi = 110  # of the PNG files (plot(..., dpi=))


def _save(fig, out: str, name: str) -> list[str]:
    os.makedirs(out, exist_ok=True)
    paths = [os.path.join(out, f"{name}.{ext}") for ext in ("png", "pdf")]
    fig.savefig(paths[0], dpi=_dpi)
    fig.savefig(paths[1])
    plt.close(fig)
    return paths


def _length(folder: str, length: Optional[float]) -> tuple[float, str]:
    """The slider length [m] to turn x / L into mm, and the axis unit; x / L itself when it is not known."""
    L = length or legacy.slider_length(folder)
    if L is None:
        rail = _rail_file(folder)
        if rail is not None:
            try:
                import hdisim
                L = hdisim.geometry(rail, nx=3, ny=3)["length_m"]
            except Exception:  # no compiled module, or a rail.dat it cannot read: stay normalized
                L = None
    return (L * 1e3, "mm") if L else (1.0, "slider lengths")


def _rail_file(folder: str) -> Optional[str]:
    """rail.dat in the folder or the two above it, or the one dynamic.json names."""
    j = os.path.join(folder, "dynamic.json")
    if os.path.isfile(j):
        import json
        try:
            with open(j) as f:
                rail = json.load(f).get("rail")
            if rail and os.path.isfile(rail):
                return rail
        except (OSError, ValueError):
            pass
    here = os.path.abspath(folder)
    for f in (here, os.path.dirname(here), os.path.dirname(os.path.dirname(here))):
        p = os.path.join(f, "rail.dat")
        if os.path.isfile(p):
            return p
    return None


def _title(folder: str, what: str) -> str:
    return f"{what} — {os.path.basename(os.path.abspath(folder))}"


def plot_grid(folder: str, out: str, run: int = 1, length: Optional[float] = None, **_) -> list[str]:
    x, y = legacy.run_grid(folder, run)
    s, unit = _length(folder, length)
    X, Y = x * s, y * s
    fig = plt.figure(figsize=(11, 5.2))
    ax = fig.add_subplot(1, 2, 1)
    for v in X:
        ax.plot([v, v], [Y[0], Y[-1]], color="0.25", lw=0.35)
    for v in Y:
        ax.plot([X[0], X[-1]], [v, v], color="0.25", lw=0.35)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x, from the leading edge [{unit}]")
    ax.set_ylabel(f"y, from the inner edge [{unit}]")
    ax.set_title(f"grid of run {run}: {len(x)} x {len(y)} nodes")
    ax2 = fig.add_subplot(1, 2, 2)
    k = 1e3 if unit == "mm" else 1.0
    du = "um" if unit == "mm" else "slider lengths"
    ax2.plot(0.5 * (X[1:] + X[:-1]), np.diff(X) * k, ".-", ms=2, lw=0.8, label="along x")
    ax2.plot(0.5 * (Y[1:] + Y[:-1]), np.diff(Y) * k, ".-", ms=2, lw=0.8, label="along y")
    ax2.set_yscale("log")
    ax2.set_xlabel(f"position [{unit}]")
    ax2.set_ylabel(f"node spacing [{du}]")
    ax2.set_title("node spacing (the adaptive grid's refinement)")
    ax2.legend()
    ax2.grid(True, which="both", lw=0.3)
    fig.suptitle(_title(folder, "grid"))
    fig.tight_layout()
    return _save(fig, out, "grid")


def plot_pressure(folder: str, out: str, run: int = 1, length: Optional[float] = None, **_) -> list[str]:
    return _plot_pressure(folder, out, legacy.read_pressure(folder, run), f"run {run}", "pressure", length)


def plot_pressur1(folder: str, out: str, length: Optional[float] = None, **_) -> list[str]:
    d = legacy.read_dynamic_pressure(folder)
    t = ""
    h = legacy.find(folder, "fhhist.dat")
    if h:
        t = f" at t = {legacy.read_fhhist(folder)['time_s'][-1] * 1e3:.4g} ms"
    return _plot_pressure(folder, out, d, "the end of the dynamic run" + t, "pressur1", length)


def _plot_pressure(folder: str, out: str, d: dict, what: str, name: str, length: Optional[float]) -> list[str]:
    s, unit = _length(folder, length)
    if d["x_over_L"] is None:  # no grid file beside it (the reference's multi/): node numbers
        s, unit = 1.0, "node number"
        d["x_over_L"], d["y_over_L"] = np.arange(d["gauge_over_pa"].shape[1]), np.arange(d["gauge_over_pa"].shape[0])
    X, Y = np.meshgrid(d["x_over_L"] * s, d["y_over_L"] * s)
    P = d["gauge_over_pa"]
    fig = plt.figure(figsize=(12, 5.2))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    stride = max(1, round(len(d["x_over_L"]) / 64))  # a 64 x 64 surface reads as well and draws fast
    ax.plot_surface(X, Y, P, cmap="viridis", rstride=stride, cstride=stride, linewidth=0, antialiased=False, rasterized=True)
    ax.set_xlabel(f"x [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    ax.zaxis.set_rotate_label(False)
    ax.set_zlabel("(p - pa) / pa", rotation=90)
    ax.view_init(elev=28, azim=-60)
    ax.set_title("pressure surface (p3d)")
    ax2 = fig.add_subplot(1, 2, 2)
    # blue below ambient, red above; logarithmic beyond +-0.1 (suction of -0.9 beside peaks of 30 stay visible)
    lim = max(abs(P.min()), P.max(), 1e-6)
    norm = colors.SymLogNorm(linthresh=0.1, linscale=0.5, vmin=-lim, vmax=lim)
    m = ax2.pcolormesh(X, Y, P, cmap="RdBu_r", norm=norm, shading="auto", rasterized=True)
    ticks = [t for t in (-30, -10, -3, -1, -0.3, -0.1, 0, 0.1, 0.3, 1, 3, 10, 30, 100) if abs(t) <= lim]
    cb = fig.colorbar(m, ax=ax2, ticks=ticks)
    cb.ax.set_yticklabels([f"{t:g}" for t in ticks])
    cb.set_label("(p - pa) / pa  (logarithmic beyond +-0.1)")
    i = np.unravel_index(np.argmax(P), P.shape)
    ax2.plot(X[i], Y[i], "k+", ms=10)
    ax2.annotate(f"max {P.max():.2f}", (X[i], Y[i]), textcoords="offset points", xytext=(-90, 30),
                 bbox=dict(boxstyle="round", fc="w", alpha=0.85), arrowprops=dict(arrowstyle="->"))
    ax2.set_aspect("equal" if unit != "node number" else "auto")
    ax2.set_xlabel(f"x, from the leading edge [{unit}]")
    ax2.set_ylabel(f"y, from the inner edge [{unit}]")
    ax2.set_title(f"pressure map, {what}:\nmin {P.min():.3f}, max {P.max():.2f}")
    fig.suptitle(_title(folder, name))
    fig.tight_layout()
    return _save(fig, out, name)


def plot_spacing(folder: str, out: str, run: int = 1, length: Optional[float] = None, **_) -> list[str]:
    d = legacy.read_spacing(folder, run)
    s, unit = _length(folder, length)
    X = d["x_over_L"] * s
    Y = d["y_m"] * 1e3  # the file gives y in metres (x over L)
    H = d["spacing_nm"]
    fig, ax = plt.subplots(figsize=(8, 6))
    m = ax.pcolormesh(X, Y, H, cmap="magma", norm=colors.LogNorm(vmin=max(H.min(), 1e-3), vmax=H.max()),
                      shading="auto", rasterized=True)
    cb = fig.colorbar(m, ax=ax)
    cb.set_label("spacing [nm] (log scale)")
    i = np.unravel_index(np.argmin(H), H.shape)
    ax.plot(X[i[1]], Y[i[0]], "c*", ms=12)
    ax.annotate(f"min {H.min():.3f} nm", (X[i[1]], Y[i[0]]), textcoords="offset points", xytext=(-120, -30),
                bbox=dict(boxstyle="round", fc="w", alpha=0.85), arrowprops=dict(arrowstyle="->"))
    ax.set_aspect("equal" if unit == "mm" else "auto")
    ax.set_xlabel(f"x, from the leading edge [{unit}]")
    ax.set_ylabel("y, from the inner edge [mm]")
    ax.set_title(f"slider-disk spacing, run {run}")
    fig.tight_layout()
    return _save(fig, out, "spacing")


def _rail_outlines(ax, folder: str, scale: float):
    """rail.dat's rail outlines and points of interest (via the compiled module); False when not available."""
    rail = _rail_file(folder)
    if rail is None:
        return False
    try:
        import hdisim
        g = hdisim.geometry(rail, nx=3, ny=3)
    except Exception:
        return False
    for r in g["rails"]:
        v = np.vstack([r["vertices_m"], r["vertices_m"][:1]]) * scale
        ax.plot(v[:, 0], v[:, 1], color="k", lw=0.6)
    for k, p in enumerate(g["points_of_interest"], 1):
        ax.plot(p["x_m"] * scale, p["y_m"] * scale, "r^", ms=6)
        ax.annotate(str(k), (p["x_m"] * scale, p["y_m"] * scale), color="r", textcoords="offset points",
                    xytext=(4, 4))
    return True


def plot_rail2d(folder: str, out: str, length: Optional[float] = None, **_) -> list[str]:
    d = legacy.read_geom(folder)
    s, unit = _length(folder, length)
    X, Y = d["x_over_L"] * s, d["y_over_L"] * s
    H = d["height_m"] * 1e6  # um
    fig, ax = plt.subplots(figsize=(8, 6.2))
    levels = np.unique(np.round(H, 4))
    if len(levels) <= 12:  # few levels: a discrete map
        bounds = np.concatenate([[levels[0] - 0.01], 0.5 * (levels[1:] + levels[:-1]), [levels[-1] + 0.01]])
        norm = colors.BoundaryNorm(bounds, 256)
    else:
        norm = None
    m = ax.pcolormesh(X, Y, H, cmap="terrain", norm=norm, shading="auto", rasterized=True)
    cb = fig.colorbar(m, ax=ax)
    cb.set_label("surface height above the reference plane [um] (recesses negative)")
    outlined = unit == "mm" and _rail_outlines(ax, folder, 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x, from the leading edge [{unit}]")
    ax.set_ylabel(f"y, from the inner edge [{unit}]")
    ax.set_title("rails (geom.dat)" + (" with rail.dat's outlines and points of interest" if outlined else ""))
    fig.tight_layout()
    return _save(fig, out, "rail2d")


def plot_rail3d(folder: str, out: str, length: Optional[float] = None, **_) -> list[str]:
    d = legacy.read_geom(folder)
    s, unit = _length(folder, length)
    X, Y = np.meshgrid(d["x_over_L"] * s, d["y_over_L"] * s)
    H = d["height_m"] * 1e6
    fig = plt.figure(figsize=(9, 6.5))
    ax = fig.add_subplot(projection="3d")
    stride = max(1, round(len(d["x_over_L"]) / 96))
    ax.plot_surface(X, Y, H, cmap="viridis", rstride=stride, cstride=stride, linewidth=0, antialiased=False, rasterized=True)
    ax.set_xlabel(f"x, from the leading edge [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    ax.zaxis.set_rotate_label(False)
    ax.set_zlabel("height [um]", rotation=90)
    ax.set_box_aspect((1.0, 0.82, 0.35))
    ax.view_init(elev=50, azim=-70)
    ax.set_title("air bearing surface (geom.dat), recesses down")
    fig.tight_layout()
    return _save(fig, out, "rail3d")


def plot_stiffness(folder: str, out: str, **_) -> list[str]:
    runs = [r for r in legacy.read_result(folder) if r["stiffness"] is not None]
    if not runs:
        raise PlotError(f"{folder}/result.dat holds no stiffness matrix (istiff = 0?)")
    n = len(runs)
    fig, axes = plt.subplots(1, n, figsize=(5.2 * n + 1.8, 5.2), squeeze=False)
    rows = ["load [g]", "pitch torque [uN m]", "roll torque [uN m]"]
    cols = ["per nm of hm", "per urad of pitch", "per urad of roll"]
    for ax, r in zip(axes[0], runs):
        K = r["stiffness"]
        # the rows have different units: each entry is coloured relative to its row's largest magnitude
        R = K / np.maximum(np.abs(K).max(axis=1, keepdims=True), 1e-300)
        ax.imshow(R, cmap="RdBu_r", vmin=-1, vmax=1)
        for i in range(3):
            for j in range(3):
                ax.text(j, i, f"{K[i, j]:.4g}", ha="center", va="center", fontsize=10,
                        color="w" if abs(R[i, j]) > 0.6 else "k")
        ax.set_xticks(range(3), cols, rotation=15)
        ax.set_yticks(range(3), rows)
        ax.set_title(f"radius {r['radius_no']}, rpm {r['rpm_no']}, altitude {r['altitude_no']}:\n"
                     f"hm {r['hm_nm']:.3f} nm, pitch {r['pitch_urad']:.2f} urad", fontsize=10)
    fig.suptitle("air bearing stiffness (result.dat): change of the load and torques\nper change of hm, pitch "
                 "and roll\n(colour: each entry against the largest of its row)")
    fig.tight_layout()
    return _save(fig, out, "stiffness")


def _time_axis(t):
    return t * 1e3, "time [ms]"


def plot_history(folder: str, out: str, point: int = 1, **_) -> list[str]:
    h = legacy.read_hpoint(folder)
    n = h["spacing_m"].shape[1]
    if not 1 <= point <= n:
        raise PlotError(f"hpoint.dat has points 1..{n}, asked for {point}")
    t, tl = _time_axis(h["time_s"])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, h["spacing_m"][:, point - 1] * 1e9, lw=1)
    ax.set_xlabel(tl)
    ax.set_ylabel(f"spacing at point {point} [nm]")
    ax.set_title(f"settling history at point of interest {point} (hpoint.dat)")
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    return _save(fig, out, "history")


def plot_fly4p(folder: str, out: str, **_) -> list[str]:
    h = legacy.read_hpoint(folder)
    f = legacy.read_fhhist(folder)
    t, tl = _time_axis(h["time_s"])
    fig, axes = plt.subplots(3, 2, figsize=(10, 8.5), sharex=True)
    for k in range(4):
        ax = axes.flat[k]
        if k < h["spacing_m"].shape[1]:
            ax.plot(t, h["spacing_m"][:, k] * 1e9, lw=1)
            ax.set_ylabel(f"FH at point {k + 1} [nm]")
        else:
            ax.text(0.5, 0.5, f"no point {k + 1} in hpoint.dat", ha="center", transform=ax.transAxes)
        ax.grid(True, lw=0.3)
    tf, _ = _time_axis(f["time_s"])
    axes[2, 0].plot(tf, f["pitch_rad"] * 1e6, lw=1, color="C1")
    axes[2, 0].set_ylabel("pitch [urad]")
    axes[2, 1].plot(tf, f["roll_rad"] * 1e6, lw=1, color="C2")
    axes[2, 1].set_ylabel("roll [urad] (+ inner edge higher)")
    for ax in axes[2]:
        ax.set_xlabel(tl)
        ax.grid(True, lw=0.3)
    fig.suptitle("fly4p: flying heights at the points of interest, pitch and roll")
    fig.tight_layout()
    return _save(fig, out, "fly4p")


def _plot_force(folder: str, out: str, unit: str) -> list[str]:
    d = legacy.read_load(folder)
    k = 1.0 / 9.81e-3 if unit == "g" else 1.0  # the files' gram-force (9.81)
    t, tl = _time_axis(d["time_s"])
    fig, ax = plt.subplots(figsize=(8, 4.8))
    ax.plot(t, d["force_N"] * k, lw=1.2, label="total")
    ax.plot(t, d["force_pos_N"] * k, lw=1, label="positive")
    ax.plot(t, d["force_neg_N"] * k, lw=1, label="negative (suction)")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel(tl)
    ax.set_ylabel(f"air bearing force [{'g' if unit == 'g' else 'N'}]")
    ax.set_title(f"air bearing force (load.dat), in {'grams' if unit == 'g' else 'newtons'}", pad=24)
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, frameon=False, fontsize=9)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    return _save(fig, out, "force1g" if unit == "g" else "force1n")


def plot_force1g(folder: str, out: str, **_) -> list[str]:
    return _plot_force(folder, out, "g")


def plot_force1n(folder: str, out: str, **_) -> list[str]:
    return _plot_force(folder, out, "N")


PLOTS: dict[str, Callable[..., list[str]]] = {
    "grid": plot_grid, "pressure": plot_pressure, "spacing": plot_spacing, "rail2d": plot_rail2d,
    "rail3d": plot_rail3d, "stiffness": plot_stiffness, "history": plot_history, "fly4p": plot_fly4p,
    "force1g": plot_force1g, "force1n": plot_force1n, "pressur1": plot_pressur1,
}

# the files each plot reads (for "all": the plots a folder has the files of)
NEEDS = {"grid": ["x.dat", "y.dat"], "pressure": ["press01.dat"], "spacing": ["FHSpacingGrid01.dat"], "rail2d": ["geom.dat"],
         "rail3d": ["geom.dat"], "stiffness": ["result.dat"], "history": ["hpoint.dat"],
         "fly4p": ["hpoint.dat", "fhhist.dat"], "force1g": ["load.dat"], "force1n": ["load.dat"],
         "pressur1": ["p2.dat", "x.dat", "y.dat"]}


def available(folder: str) -> list[str]:
    """The plots whose files the folder holds."""
    names = []
    for what, files in NEEDS.items():
        if all(legacy.find(folder, f) for f in files):
            if what == "stiffness" and not any(r["stiffness"] is not None for r in legacy.read_result(folder)):
                continue
            names.append(what)
    return names


def plot(what: str, folder: str, out: Optional[str] = None, dpi: int = 110, **options) -> list[str]:
    """Makes plot ``what`` ("all": every plot the folder's files allow) from the files in ``folder``; writes
    <what>.png (at ``dpi``) and .pdf into ``out`` (default: folder/plots). Options: run (the NN of the steady
    files), point (history's point of interest), length (slider length [m] when the files do not give it).
    Returns the files written."""
    global _dpi
    _dpi = dpi
    what = ALIASES.get(what, what)
    out = out or os.path.join(folder, "plots")
    if what == "all":
        names = available(folder)
        if not names:
            raise PlotError(f"{folder}: none of the files the plots read is there")
        return [p for n in names for p in PLOTS[n](folder, out, **options)]
    if what not in PLOTS:
        raise PlotError(f"unknown plot '{what}': expected one of {', '.join(list(PLOTS) + ['p3d', 'all'])}")
    try:
        return PLOTS[what](folder, out, **options)
    except FileNotFoundError as e:
        raise PlotError(f"{what}: {e}") from e

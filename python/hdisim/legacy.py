"""Readers of the legacy output files (the reference's and hdisim's, docs/formats.md), plain or gzipped: every
reader takes ``name`` and also finds ``name.gz``. Values come back in SI unless the name says otherwise.

Steady solver: x.dat / y.dat and xNN.dat / yNN.dat (node positions over the slider length), geom.dat (surface
height above the reference plane [m], on x.dat x y.dat), pressNN.dat ((p - pa) / pa on xNN x yNN),
FHSpacingGridNN.dat (x / L, y [m], spacing [nm] per node), result.dat (attitude, forces, stiffness per run).
Dynamic simulator (4.21): fhhist.dat (t, hm, pitch, roll in 4.21's sign, off-track), hpoint.dat (t, spacing at
each point of interest [m]), load.dat (t, force [kgf], xf, yf, positive, negative force [kgf]).
"""
from __future__ import annotations

import gzip
import os
import re
from typing import Optional

import numpy as np

KGF = 9.81  # the 4.21 files' kilogram-force [N] (docs/formats.md "Dynamic outputs")
GF_STANDARD = 9.80665e-3  # result.dat's gram [N]


def find(folder: str, name: str) -> Optional[str]:
    """The path of ``name`` or ``name.gz`` in ``folder`` (None when neither is there)."""
    for n in (name, name + ".gz"):
        p = os.path.join(folder, n)
        if os.path.isfile(p):
            return p
    return None


def need(folder: str, name: str) -> str:
    p = find(folder, name)
    if p is None:
        raise FileNotFoundError(f"{os.path.join(folder, name)} (or .gz) is not there")
    return p


def _open(path: str):
    return gzip.open(path, "rt", encoding="latin-1") if path.endswith(".gz") else open(path, encoding="latin-1")


def _numbers(path: str) -> np.ndarray:
    """All numbers of a numeric file, row by row (Fortran's E formats, also '-.69E-02' and 'D' exponents)."""
    with _open(path) as f:
        text = f.read().replace("D", "E").replace("d", "e")
    rows = [np.array(line.split(), dtype=float) for line in text.splitlines() if line.strip()]
    return rows


def read_matrix(path: str) -> np.ndarray:
    """A matrix file (one line per grid row y[j], nx values each) as a (ny, nx) array."""
    rows = _numbers(path)
    n = {len(r) for r in rows}
    if len(n) != 1:
        raise ValueError(f"{path}: rows of different lengths {sorted(n)}")
    return np.vstack(rows)


def read_grid(path: str) -> np.ndarray:
    """x.dat / y.dat: node positions over the slider length (x / L), all values of the file in order."""
    return np.concatenate(_numbers(path))


def read_columns(path: str) -> np.ndarray:
    """A file of rows with the same number of columns (fhhist.dat, hpoint.dat, load.dat) as a (rows, cols) array."""
    return read_matrix(path)


def slider_length(folder: str) -> Optional[float]:
    """The slider length [m] from result.dat's LENGTH(MM) line, or from rail.dat in the folder or its parent."""
    p = find(folder, "result.dat")
    if p:
        with _open(p) as f:
            for line in f:
                m = re.match(r"\s*LENGTH\(MM\)\s*:\s*([-+0-9.Ee]+)", line)
                if m:
                    return float(m.group(1)) * 1e-3
    return None


def run_grid(folder: str, run: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """The grid of a run, xNN.dat / yNN.dat (x.dat / y.dat when the run has none), as x / L and y / L."""
    for xs, ys in ((f"x{run:02d}.dat", f"y{run:02d}.dat"), ("x.dat", "y.dat")):
        px, py = find(folder, xs), find(folder, ys)
        if px and py:
            return read_grid(px), read_grid(py)
    raise FileNotFoundError(f"{folder}: no x{run:02d}.dat / y{run:02d}.dat or x.dat / y.dat")


def read_pressure(folder: str, run: int = 1) -> dict:
    """pressNN.dat with its grid: {"x_over_L", "y_over_L", "gauge_over_pa"} ((p - pa) / pa, (ny, nx)); the grid is
    None when neither xNN.dat / yNN.dat nor x.dat / y.dat is there."""
    p = read_matrix(need(folder, f"press{run:02d}.dat"))
    try:
        x, y = run_grid(folder, run)
    except FileNotFoundError:  # a folder of pressure files only: the caller decides (node numbers)
        return {"x_over_L": None, "y_over_L": None, "gauge_over_pa": p}
    if p.shape != (len(y), len(x)):
        raise ValueError(f"press{run:02d}.dat is {p.shape}, its grid {len(y)} x {len(x)}")
    return {"x_over_L": x, "y_over_L": y, "gauge_over_pa": p}


def read_geom(folder: str) -> dict:
    """geom.dat on x.dat x y.dat: {"x_over_L", "y_over_L", "height_m"} (surface above the reference plane, (ny, nx):
    recesses negative)."""
    h = read_matrix(need(folder, "geom.dat"))
    x, y = read_grid(need(folder, "x.dat")), read_grid(need(folder, "y.dat"))
    if h.shape != (len(y), len(x)):
        raise ValueError(f"geom.dat is {h.shape}, x.dat / y.dat {len(y)} x {len(x)}")
    return {"x_over_L": x, "y_over_L": y, "height_m": h}


def read_spacing(folder: str, run: int = 1) -> dict:
    """FHSpacingGridNN.dat: {"x_over_L" (nx), "y_m" (ny), "spacing_nm" (ny, nx)} (x fastest in the file)."""
    # G18.12 fields: fixed width, and a value of 12 digits with an exponent fills its field (no blank between)
    with _open(need(folder, f"FHSpacingGrid{run:02d}.dat")) as f:
        a = np.array([[float(line[k:k + 18]) for k in (0, 18, 36)] for line in f if line.strip()])
    x = np.unique(a[:, 0])
    nx = len(x)
    if a.shape[0] % nx:
        raise ValueError(f"FHSpacingGrid{run:02d}.dat: {a.shape[0]} rows are not a whole number of {nx}-node lines")
    ny = a.shape[0] // nx
    return {"x_over_L": a[:nx, 0], "y_m": a[::nx, 1], "spacing_nm": a[:, 2].reshape(ny, nx)}


_num = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?"


def read_result(folder: str) -> list[dict]:
    """result.dat's run blocks: per block {"radius_no", "rpm_no", "altitude_no", "sensitivity", "error",
    "hm_nm", "pitch_urad", "roll_urad", "poi": [(x_mm, y_mm, h_nm)], "min_nm", "forces_g": {...},
    "stiffness": (3, 3) in the file's units (rows load g, pitch and roll torque uN m; columns per nm, per urad
    pitch, per urad roll) or None}."""
    with _open(need(folder, "result.dat")) as f:
        lines = f.read().splitlines()
    runs = []
    i = 0
    while i < len(lines):
        m = re.match(r"\s*RADIUS NO\.\s*(\d+)\s+RPM\s+NO\.\s*(\d+)\s+ALTIT\. NO\.\s*(\d+)\s+SENSI\. NO\.\s*([-+]?\d+)",
                     lines[i])
        if not m:
            i += 1
            continue
        r = {"radius_no": int(m.group(1)), "rpm_no": int(m.group(2)), "altitude_no": int(m.group(3)),
             "sensitivity": int(m.group(4)), "stiffness": None, "forces_g": {}, "poi": []}
        j = i + 1
        while j < len(lines) and "NOMINAL HM" not in lines[j]:
            j += 1
        vals = [float(v.replace("D", "E")) for v in re.findall(_num, lines[j + 1])]
        r["error"], r["hm_nm"], r["pitch_urad"], r["roll_urad"] = vals[:4]
        k = j + 2
        while k < len(lines) and not re.match(r"\s*RADIUS NO\.", lines[k]) and "HDISIM:" not in lines[k]:
            line = lines[k]
            if line.strip().startswith("H("):
                pts = re.findall(r"H\(\s*(" + _num + r")\s*,\s*(" + _num + r")\)", line)
                hs = [float(v) for v in re.findall(_num, lines[k + 1])]
                r["poi"] = [(float(a), float(b), h) for (a, b), h in zip(pts, hs)]
            mm = re.match(r"\s*MIN\. HEIGHT\s*=\s*(" + _num + ")", line)
            if mm:
                r["min_nm"] = float(mm.group(1))
            fm = re.match(r"\s*([A-Z][A-Z \-]*?)\s*FORCE\(G\):\s*(" + _num + ")", line)
            if fm:
                r["forces_g"][fm.group(1).strip().lower()] = float(fm.group(2))
            if "STIFFNESS MATRIX" in line:
                r["stiffness"] = np.array([[float(v) for v in re.findall(_num, lines[k + q].split(")", 1)[1])]
                                           for q in (1, 2, 3)])
            k += 1
        runs.append(r)
        i = k
    return runs


def read_fhhist(folder: str) -> dict:
    """fhhist.dat: {"time_s", "hm_m", "pitch_rad", "roll_rad" (hdisim's / CML Air's sign: + inner edge higher),
    "roll_421_rad" (the file's), "offtrack_m"}."""
    a = read_columns(need(folder, "fhhist.dat"))
    return {"time_s": a[:, 0], "hm_m": a[:, 1], "pitch_rad": a[:, 2], "roll_rad": -a[:, 3], "roll_421_rad": a[:, 3],
            "offtrack_m": a[:, 4] if a.shape[1] > 4 else np.zeros(len(a))}


def read_hpoint(folder: str) -> dict:
    """hpoint.dat: {"time_s", "spacing_m" (rows, points)}."""
    a = read_columns(need(folder, "hpoint.dat"))
    return {"time_s": a[:, 0], "spacing_m": a[:, 1:]}


def read_load(folder: str) -> dict:
    """load.dat: {"time_s", "force_N", "force_pos_N", "force_neg_N", "xf_over_L", "yf_over_L"} (the file's kgf
    times 9.81, as the 4.21 files mean it)."""
    a = read_columns(need(folder, "load.dat"))
    return {"time_s": a[:, 0], "force_N": a[:, 1] * KGF, "xf_over_L": a[:, 2], "yf_over_L": a[:, 3],
            "force_pos_N": a[:, 4] * KGF, "force_neg_N": a[:, 5] * KGF}


def read_dynamic_pressure(folder: str) -> dict:
    """p2.dat (the dynamic run's last pressure, P = p / pa) on x.dat x y.dat: {"x_over_L", "y_over_L",
    "gauge_over_pa"} ((p - pa) / pa, (ny, nx))."""
    P = read_matrix(need(folder, "p2.dat"))
    x, y = read_grid(need(folder, "x.dat")), read_grid(need(folder, "y.dat"))
    if P.shape != (len(y), len(x)):
        raise ValueError(f"p2.dat is {P.shape}, x.dat / y.dat {len(y)} x {len(x)}")
    return {"x_over_L": x, "y_over_L": y, "gauge_over_pa": P - 1.0}

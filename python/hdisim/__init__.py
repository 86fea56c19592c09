"""hdisim: head-disk interface simulation from Python.

Read a case (a folder with rail.dat + run.dat or dynamics.def, a run.dat, a dynamics.def or a TOML case), change
its parameters, run the geometry, fly and dynamic jobs of the C++ library, and get the results as dicts of numbers
and numpy arrays whose keys carry their SI unit (``hm_m``, ``pressure_Pa``, ``time_s``). Fields are (ny, nx)
arrays: row j is the grid line y = y_m[j], as in the legacy files.

    >>> import hdisim
    >>> case = hdisim.read_case("examples/tfc3")
    >>> case.run.nx = case.run.ny = 97
    >>> result = hdisim.fly(case, out="out/py")
    >>> result["runs"][0]["hm_m"], result["runs"][0]["fields"]["pressure_Pa"].shape

Long runs release the GIL, call ``progress`` (a callable) as they go, and stop at Ctrl-C (or when ``progress``
raises, or on ``hdisim.interrupt()``) between two solver cycles: ``Interrupted`` (a KeyboardInterrupt) is raised,
with what was finished in its ``partial`` attribute; the result files say where the run stopped.
See docs/python.md.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

# OpenMP threads sleep at barriers (as the hdi command arranges): robust when cores are shared, and libgomp reads
# this when _core loads it.
if "OMP_WAIT_POLICY" not in os.environ and "GOMP_SPINCOUNT" not in os.environ:
    os.environ["OMP_WAIT_POLICY"] = "passive"

try:
    from . import _core
except ImportError as _e:  # the plots need no compiled part
    _core = None
    _core_error = _e

__all__ = ["read_case", "read_dynamic_case", "geometry", "fly", "dynamic", "write_vtk", "write_pvd", "interrupt",
           "Case", "DynamicCase", "Interrupted", "Error", "InputError", "ConfigError", "NumericalError"]

version = "0.1.0"


def _need_core():
    if _core is None:
        raise ImportError(f"hdisim's compiled part (_core) is not built or not importable: {_core_error}")
    return _core


class Interrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C, hdisim.interrupt() or a progress callback that raised; ``partial`` holds what was
    finished (the fly runs done, the dynamic history up to the stop) and ``message`` where it stopped."""

    def __init__(self, message: str, partial: dict):
        super().__init__(message)
        self.message = message
        self.partial = partial


if _core is not None:
    Error = _core.Error
    InputError = _core.InputError
    ConfigError = _core.ConfigError
    NumericalError = _core.NumericalError
else:  # pragma: no cover
    class Error(Exception):
        pass
    InputError = ConfigError = NumericalError = Error


def _case_path(path: str, default_name: str) -> tuple[str, str]:
    """(folder, file) of a case given as a folder or a file."""
    if os.path.isdir(path):
        return path, os.path.join(path, default_name)
    folder = os.path.dirname(path) or "."
    return folder, path


@dataclass
class Case:
    """A steady case: ``run`` holds run.dat's fields (run.dat's units: SI, skews in degrees, the load f0 in kg,
    torques in uN m), ``rail_path`` its geometry. Change fields in place before running it."""
    file: Any  # _core.CaseFile
    folder: str
    path: str

    @property
    def run(self):
        return self.file.run

    @property
    def rail_path(self) -> str:
        return self.file.rail_path

    @rail_path.setter
    def rail_path(self, value: str):
        self.file.rail_path = value

    def to_toml(self) -> str:
        return self.file.to_toml()

    def to_run_dat(self) -> str:
        return self.file.to_run_dat()


@dataclass
class DynamicCase:
    """A dynamic case: ``dyn`` holds dynamics.def's fields in SI and hdisim's signs (dynamic_case.hpp)."""
    file: Any  # _core.DynamicCaseFile
    path: str

    @property
    def dyn(self):
        return self.file.dyn

    @property
    def rail_path(self) -> str:
        return self.file.rail_path

    @property
    def folder(self) -> str:
        return self.file.folder

    def to_toml(self) -> str:
        return self.file.to_toml()

    def to_dynamics_def(self) -> str:
        return self.file.to_dynamics_def()


def read_case(path: str) -> Case:
    """Reads a steady case: a folder with rail.dat + run.dat (as the reference solver), a run.dat, or a TOML case.
    Errors are hdisim.InputError naming the file, line and field."""
    core = _need_core()
    folder, file = _case_path(path, "run.dat")
    if os.path.isdir(path):
        cf = core.CaseFile()
        cf.run = core.read_run_dat(file)
        cf.rail_path = os.path.join(folder, "rail.dat")
    else:
        cf = core.read_case_file(file)
    return Case(cf, folder, file)


def read_dynamic_case(path: str) -> DynamicCase:
    """Reads a dynamic case: a folder with dynamics.def + rail.dat, a dynamics.def (4.21 or 4.039) or a TOML
    dynamic case."""
    core = _need_core()
    _, file = _case_path(path, "dynamics.def")
    return DynamicCase(core.read_dynamic_case_file(file), file)


def geometry(rail: str, out: Optional[str] = None, nx: int = 0, ny: int = 0, convert: str = "") -> dict:
    """The geometry job: slider size, recess levels and their areas, points of interest, and the surface offset
    (recess depth) sampled on an nx x ny uniform grid (193 x 193 by default). With ``out``, also writes geom.dat,
    x.dat, y.dat and rails.svg there (and rail_<convert>.dat)."""
    return _need_core().geometry(rail, out or "", nx, ny, convert)


def _raise_if_interrupted(result: dict) -> dict:
    if result.get("interrupted"):
        raise Interrupted(result["interrupted"], result)
    return result


def fly(case: Case | str, out: Optional[str] = None, *, fixed_attitude: bool = False, fly_height: bool = False,
        attitude: Optional[tuple[float, float, float]] = None, accuracy: float = 0.0, adapt_passes: int = 1,
        direct: bool = False, tolerance: Optional[float] = None, vtk: bool = False, fields: bool = True,
        progress: Optional[Callable[[dict, int], Any]] = None) -> dict:
    """The fly job (``hdi fly``): every radius / rpm / altitude run and sensitivity case of the case, solved for
    the attitude (isolv = 1) or at it, written to ``out`` (default: the case's folder) as ``hdi fly`` writes it.

    Returns {"runs": [run, ...], "warnings", "written", "report", "output_dir"}; each run has result.csv's columns
    under the same names (``hm_m``, ``force_N``, ``k_force_hm_N_per_m``, ...), ``stiffness_SI`` (3 x 3: rows force
    [N], pitch and roll torque [N m] about the load point; columns per m toward the disk, per rad of pitch and of
    roll) and, with ``fields``, ``fields``: ``x_m``, ``y_m`` and (ny, nx) arrays ``pressure_Pa``,
    ``gauge_pressure_Pa``, ``spacing_m``, ``surface_offset_m``, ``contact_pressure_Pa``, ``imf_pressure_Pa``,
    ``shear_x_Pa``, ``shear_y_Pa`` (face values averaged to the nodes) and the face arrays ``couette_shear_x_Pa``
    (ny, nx - 1), ... ``attitude``: (hm [m], pitch [rad], roll [rad]). ``progress(run, runs)`` is called after
    each run. ``vtk``: also fieldsNN.vtr and fields.pvd for ParaView."""
    if isinstance(case, str):
        case = read_case(case)
    r = _need_core().fly(case.file, case.folder, case.path, out or "", fixed_attitude, fly_height, attitude,
                         accuracy, adapt_passes, direct, tolerance, vtk, fields, progress)
    return _raise_if_interrupted(r)


def dynamic(case: DynamicCase | str, out: Optional[str] = None, *, grid_nodes: int = 0, time_step: float = 0.0,
            end_time: float = 0.0, from_steady: bool = False, output_every: int = 1, checkpoint_every: int = 0,
            restart: str = "", threads: int = 0, vtk_every: int = 0, snapshot_every: int = 0,
            progress: Optional[Callable[[dict], Any]] = None, progress_every: int = 1) -> dict:
    """The dynamic job (``hdi dynamic``): the slider stepped from the case's attitude (or the steady one) to its
    end time, the 4.21 history files written to ``out`` (default: the case's folder).

    Returns {"status", "message", "steps", "history": {"time_s", "hm_m", "pitch_rad", "roll_rad", "z_m",
    "vz_m_per_s", "pitch_rate_rad_per_s", "roll_rate_rad_per_s", "force_N", "force_pos_N", "force_neg_N", "xc_m",
    "yc_m", "step"} (numpy arrays, a row every ``output_every`` steps from step 0), "final_state",
    "steady_attitude", "statistics", "x_m", "y_m", "snapshots": [{"time_s", "step", "pressure_Pa", "spacing_m"}]
    (every ``snapshot_every`` steps), "written"}. ``grid_nodes``, ``time_step`` [s], ``end_time`` [s]: overrides
    (0: the case's). ``vtk_every``: vtk/dynamicNNNNNN.vtr and dynamic.pvd for ParaView. ``progress(p)`` gets
    {"step", "steps", "time_s", "end_time_s", "wall_seconds", "steps_per_second", "eta_seconds", "hm_m", ...}
    every ``progress_every`` steps."""
    if isinstance(case, str):
        case = read_dynamic_case(case)
    r = _need_core().dynamic(case.file, case.path, out or "", grid_nodes, time_step, end_time, from_steady,
                             output_every, checkpoint_every, restart, threads, vtk_every, snapshot_every, progress,
                             progress_every)
    return _raise_if_interrupted(r)


def write_vtk(path: str, x_m, y_m, fields: dict, time_s: Optional[float] = None) -> None:
    """Writes a VTK rectilinear grid (.vtr) for ParaView: ``fields`` maps names (with their unit, e.g.
    "pressure_Pa") to (len(y_m), len(x_m)) arrays at the nodes."""
    _need_core().write_vtk(path, x_m, y_m, fields, time_s)


def write_pvd(path: str, steps: list[tuple[float, str]]) -> None:
    """Writes a ParaView collection (.pvd) of (time [s], .vtr file relative to the .pvd) pairs."""
    _need_core().write_pvd(path, steps)


def write_run_vtk(path: str, run: dict) -> None:
    """Writes the fields of a fly run (``fly(...)["runs"][k]``) as a .vtr, as ``hdi fly --vtk`` does."""
    f = run["fields"]
    names = ["pressure_Pa", "gauge_pressure_Pa", "spacing_m", "surface_offset_m", "contact_pressure_Pa",
             "imf_pressure_Pa", "shear_x_Pa", "shear_y_Pa"]
    write_vtk(path, f["x_m"], f["y_m"], {n: f[n] for n in names if n in f}, float(run["run"]))


def interrupt() -> None:
    """Asks the running job to stop at its next poll point (from another thread, or a callback)."""
    _need_core().interrupt()

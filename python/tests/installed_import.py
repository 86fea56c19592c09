"""Run by ctest with PYTHONPATH at an install prefix: hdisim (with its compiled part) imports from there."""
import os
import sys

import hdisim

prefix = os.path.realpath(sys.argv[1])
where = os.path.realpath(hdisim.__file__)
assert hdisim._core is not None, "the compiled part did not load"
assert where.startswith(prefix + os.sep), f"hdisim came from {where}, not from {prefix}"
g = hdisim.geometry(os.path.join(os.path.dirname(__file__), "..", "..", "examples", "tfc3", "rail.dat"), nx=5, ny=5)
assert abs(g["length_m"] - 0.85e-3) < 1e-12  # tfc3: 0.85 mm
print("hdisim", hdisim.version, "from", where)

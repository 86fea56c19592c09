"""python3 -m hdisim.plots <what> <folder> [--out DIR] [--run N] [--point N] [--length MM] (hdi plot calls this)."""
import argparse
import sys

from . import PLOTS, PlotError, plot


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="hdi plot",
        description="The reference's MATLAB plots from the legacy output files in a folder (gzipped files too); "
                    "writes <what>.png and <what>.pdf.",
        epilog="what: " + ", ".join(list(PLOTS) + ["p3d (= pressure)", "all (every plot the folder's files allow)"]))
    ap.add_argument("what")
    ap.add_argument("folder")
    ap.add_argument("-o", "--out", help="folder for the pictures (default: <folder>/plots)")
    ap.add_argument("--run", type=int, default=1, help="run number NN of the steady files (default 1)")
    ap.add_argument("--point", type=int, default=1, help="point of interest of `history` (default 1)")
    ap.add_argument("--length", type=float, help="slider length [mm] when result.dat and rail.dat are not there")
    ap.add_argument("--dpi", type=int, default=110, help="resolution of the PNG files (default 110)")
    a = ap.parse_args(argv)
    try:
        files = plot(a.what, a.folder, a.out, dpi=a.dpi, run=a.run, point=a.point,
                     length=a.length * 1e-3 if a.length else None)
    except (PlotError, ValueError, OSError) as e:
        print(f"hdi plot: error: {e}", file=sys.stderr)
        return 1
    for f in files:
        print(f"wrote {f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

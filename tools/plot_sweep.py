#!/usr/bin/env python3
"""Fly-height profile of a sweep: hm, pitch, roll and the minimum spacing against one column of results.csv.

usage: plot_sweep.py RESULTS_CSV [--x radius_m] [--group KEY] [--title TEXT] [-o profile.png]

RESULTS_CSV is the table `hdi sweep run` / `hdi sweep collect` writes (docs/sweeps.md). --x picks the abscissa
(a result column such as radius_m, skew_deg, rpm, altitude_m, or a varied key such as crown); --group draws one
line per value of a varied key (e.g. crown). Failed rows are left out and counted in the title. Needs matplotlib
(Debian: python3-matplotlib).
"""
import csv, re, sys

SCALE = {"radius_m": (1e3, "radius [mm]"), "altitude_m": (1.0, "altitude [m]"), "skew_deg": (1.0, "skew [deg]"),
         "rpm": (1.0, "speed [rpm]")}
PANELS = [("hm_m", 1e9, "hm [nm]"), ("pitch_rad", 1e6, "pitch [urad]"), ("roll_rad", 1e6, "roll [urad]"),
          ("min_spacing_m", 1e9, "minimum spacing [nm]")]


def number(text):
    """A cell as a number: a plain number, or the number of a value with its unit ("20 nm" -> 20)."""
    m = re.match(r"\s*([-+0-9.eE]+)", text)
    return float(m.group(1)) if m else float("nan")


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    path, x, group, out, title = argv[1], "radius_m", None, "profile.png", None
    i = 2
    while i < len(argv):
        a = argv[i]
        if a == "--x": x = argv[i + 1]; i += 2
        elif a == "--group": group = argv[i + 1]; i += 2
        elif a in ("-o", "--out"): out = argv[i + 1]; i += 2
        elif a == "--title": title = argv[i + 1]; i += 2
        else:
            print(f"plot_sweep.py: unknown argument {a}\n{__doc__}"); return 2
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"plot_sweep.py: {path} holds no row"); return 1
    for col in [x] + ([group] if group else []) + [p[0] for p in PANELS]:
        if col not in rows[0]:
            print(f"plot_sweep.py: {path} has no column '{col}' (columns: {', '.join(rows[0])})"); return 1
    ok = [r for r in rows if r["status"] == "ok"]
    failed = len(rows) - len(ok)
    try:
        import matplotlib
    except ImportError:
        print("plot_sweep.py: needs matplotlib (Debian: apt-get install python3-matplotlib, then /usr/bin/python3)")
        return 1
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sx, xlabel = SCALE.get(x, (1.0, x))
    groups = {}
    for r in ok:
        groups.setdefault(r[group] if group else "", []).append(r)
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True)
    for ax, (col, s, label) in zip(axes.flat, PANELS):
        for g, rs in sorted(groups.items(), key=lambda kv: number(kv[0]) if kv[0] else 0):
            rs = sorted(rs, key=lambda r: number(r[x]))
            ax.plot([number(r[x]) * sx for r in rs], [number(r[col]) * s for r in rs], "o-", ms=3.5,
                    label=f"{group} {g}" if group else None)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    if group:
        axes[0][0].legend(fontsize=8)
    fig.suptitle((title or f"{path}") + (f"  ({failed} failed run(s) left out)" if failed else ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out} ({len(ok)} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""Grid convergence of a steady case: flies it with `hdi fly` on a series of grids and prints a table.

usage: steady_convergence.py HDI CASE_FOLDER [--models reference|consistent] [--uniform] [--grids 193 385 ...]
       [--work DIR]

CASE_FOLDER holds rail.dat and run.dat. The run.dat is converted to a TOML case (hdi convert), its grid, adaptive
switch and [models] set, and flown once per grid; the table lists hm / pitch / roll, the run's own error estimate
(Richardson, docs/design.md) and the wall time. docs/validation.md quotes its output.
"""
import json, os, re, subprocess, sys, time

def main(argv):
    if len(argv) < 3:
        print(__doc__); return 2
    hdi, case = argv[1], os.path.abspath(argv[2])
    models, uniform, grids, work = "reference", False, [193, 257, 385, 513, 769], "/tmp/hdisim_convergence"
    i = 3
    while i < len(argv):
        a = argv[i]
        if a == "--models": models = argv[i + 1]; i += 2
        elif a == "--uniform": uniform = True; i += 1
        elif a == "--work": work = argv[i + 1]; i += 2
        elif a == "--grids":
            grids = []
            i += 1
            while i < len(argv) and argv[i].isdigit(): grids.append(int(argv[i])); i += 1
        else: print(f"unknown argument {a}"); return 2
    os.makedirs(work, exist_ok=True)
    base = os.path.join(work, "case.toml")
    subprocess.run([hdi, "convert", os.path.join(case, "run.dat"), base], check=True, stdout=subprocess.DEVNULL)
    text = open(base).read()
    text = re.sub(r'\nrail = "[^"]*"', f'\nrail = "{os.path.join(case, "rail.dat")}"', text)
    text = re.sub(r'\nadaptive_grid = \w+', f'\nadaptive_grid = {"false" if uniform else "true"}', text)
    text = re.sub(r'\ndrag = "\w+"', f'\ndrag = "{models}"', text)
    text = re.sub(r'\ngravity = "\w+"', f'\ngravity = "{"reference" if models == "reference" else "standard"}"', text)
    print(f"{os.path.basename(case)}: {'uniform' if uniform else 'adapted once'}, models {models}")
    print(f"{'grid':>6} {'hm nm':>9} {'pitch ur':>9} {'roll ur':>8} | {'est hm':>7} {'est p':>7} {'est r':>7} | {'s':>6}")
    for n in grids:
        t = re.sub(r'(\[grid\.x\]\s*\nnodes = )\d+', rf'\g<1>{n}', text)
        t = re.sub(r'(\[grid\.y\]\s*\nnodes = )\d+', rf'\g<1>{n}', t)
        path = os.path.join(work, f"case{n}.toml")
        open(path, "w").write(t)
        out = os.path.join(work, f"out{n}")
        t0 = time.time()
        p = subprocess.run([hdi, "fly", path, "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        dt = time.time() - t0
        try:
            r = json.load(open(os.path.join(out, "result.json")))["runs"][0]
        except Exception as e:  # a failed run: say so and go on
            print(f"{n:>6} failed: {p.stderr.strip()[:200]} {e}"); continue
        est = lambda k, s: f"{r[k] * s:+7.3f}" if isinstance(r.get(k), (int, float)) else f"{'-':>7}"
        print(f"{n:>6} {r['hm_m'] * 1e9:9.4f} {r['pitch_rad'] * 1e6:9.3f} {r['roll_rad'] * 1e6:8.3f} | "
              f"{est('err_hm_m', 1e9)} {est('err_pitch_rad', 1e6)} {est('err_roll_rad', 1e6)} | {dt:6.1f}", flush=True)
    return 0

if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""The JSON files hdi writes parse with Python's json module, and their provenance is right.

Usage: json_files.py HDI SOURCE_DIR WORK_DIR

Runs hdi fly (tfc3 at the reference's attitude), hdi dynamic (tfc3-dynamic, 33 x 33, 20 steps) and hdi geometry,
then checks with Python's own modules, independent of hdisim's C++: every JSON file loads with json; each input in
provenance.json has the SHA-256 hashlib computes and the size the file system gives; the command line is the one
run; the model choices and grid are those of the case; dynamic.json's final state is the last row of dynamic.csv
(written with 17 significant digits) as the very same double. Prints PASS or FAIL lines.
"""
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path} does not parse with Python's json module: {e}")


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} exited with {r.returncode}: {r.stdout}{r.stderr}")


def check_provenance(folder, cmd, job):
    p = load(os.path.join(folder, "provenance.json"))
    if p["job"] != job:
        fail(f"{folder}: job {p['job']!r}, expected {job!r}")
    if p["command_line"] != cmd:
        fail(f"{folder}: command line {p['command_line']}, expected {cmd}")
    if not p["commit"] or not p["version"] or not p["host"]:
        fail(f"{folder}: commit, version or host missing: {p}")
    if not p["start_time_utc"] <= p["end_time_utc"]:
        fail(f"{folder}: start {p['start_time_utc']} after end {p['end_time_utc']}")
    if not p["inputs"]:
        fail(f"{folder}: no inputs recorded")
    for f in p["inputs"]:
        path = f["path"] if os.path.isabs(f["path"]) else os.path.join(p["working_directory"], f["path"])
        with open(path, "rb") as fh:
            data = fh.read()
        if f["sha256"] != hashlib.sha256(data).hexdigest():
            fail(f"{folder}: SHA-256 of {path}: {f['sha256']}, hashlib says {hashlib.sha256(data).hexdigest()}")
        if f["bytes"] != len(data):
            fail(f"{folder}: {path} has {len(data)} bytes, provenance says {f['bytes']}")
    for name in p["outputs"]:
        if not os.path.exists(os.path.join(folder, name)):
            fail(f"{folder}: output {name} listed but not there")
    return p


def main():
    hdi, src, work = sys.argv[1:4]
    work = os.path.join(work, "json_files")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    fly = os.path.join(work, "fly")
    cmd = [hdi, "fly", os.path.join(src, "examples/tfc3"), "--fixed-attitude", "--attitude", "6.8718", "117.281",
           "-2.175", "--out", fly]
    run(cmd)
    p = check_provenance(fly, cmd, "fly")
    roles = sorted(f["role"] for f in p["inputs"])
    if roles != ["rail", "run"]:
        fail(f"fly inputs {roles}, expected rail and run")
    if p["models"].get("drag") != "reference" or p["models"].get("solution") != "fixed attitude":
        fail(f"fly models {p['models']}")
    if (p["grid"]["nx"], p["grid"]["ny"]) != (193, 193):
        fail(f"fly grid {p['grid']}")
    r = load(os.path.join(fly, "result.json"))
    run1 = r["runs"][0]
    if not run1["ok"] or not 6.8e-9 < run1["hm_m"] < 6.9e-9 or r["provenance"]["inputs"] != p["inputs"]:
        fail(f"result.json: {run1['status']}, hm {run1['hm_m']}")
    print("PASS: hdi fly's result.json and provenance.json")

    dyn = os.path.join(work, "dyn")
    cmd = [hdi, "dynamic", os.path.join(src, "examples/tfc3-dynamic"), "--grid", "33", "--end-time", "2e-6",
           "--threads", "1", "--out", dyn]
    run(cmd)
    p = check_provenance(dyn, cmd, "dynamic")
    if p["threads"] != {"requested": 1, "used": 1}:
        fail(f"dynamic threads {p['threads']}")
    d = load(os.path.join(dyn, "dynamic.json"))
    with open(os.path.join(dyn, "dynamic.csv")) as f:
        rows = [line.strip().split(",") for line in f if line.strip()]
    last = dict(zip(rows[0], rows[-1]))
    for key in ("time_s", "hm_m", "pitch_rad", "roll_rad", "z_m", "vz_m_per_s", "force_N"):
        a, b = d["final_state"][key], float(last[key])
        if a != b or math.copysign(1, a) != math.copysign(1, b):
            fail(f"dynamic.json {key} = {a!r}, dynamic.csv's last row {b!r}: not the same double")
    print("PASS: hdi dynamic's dynamic.json and provenance.json")

    geo = os.path.join(work, "geo")
    cmd = [hdi, "geometry", os.path.join(src, "examples/tfc3/rail.dat"), "--out", geo]
    run(cmd)
    check_provenance(geo, cmd, "geometry")
    print("PASS: hdi geometry's provenance.json")


if __name__ == "__main__":
    main()

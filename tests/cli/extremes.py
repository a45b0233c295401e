#!/usr/bin/env python3
"""Stability at the extremes (issue 9): the single-wheel rig and a press scene run across
the range of every parameter a user may set, one at a time from a base case. Each run must
exit 0, write only finite numbers (summary.json, sweep.csv, rig_series.csv / series.csv),
keep its forces within a stated multiple of the load, and either be plausible against a
stated reference or say why not in a `scm: warning:` line.

  tests/cli/extremes.py SCM SOURCE_DIR WORK_DIR [--long]

The rig's base: the Bekker wheel of datasets/scenes/wheel-sinkage-dry-sand.json (dry sand,
r 0.15 m, b 0.1 m, W 100 N, Bekker's assumptions) at 10 mm and dt 0.01 s for 4 s, the last
quarter averaged. Reference: Bekker's sinkage with the run's own b* (`bekker_exact_bstar`),
plausible within 15 % (friction, where switched on, carries a few per cent of the load).
Bound: |F| <= 25 W + the force at the start (a wheel started in the soil first meets the
soil's full resistance at that depth: Bekker's pressure over its buried arc). The press:
the 0.15 m probe of probe-press-dry-sand.json pushed 2 cm (a prescribed motion) across grid, n,
phi, c, dt and a start 1 cm under the surface: its force against the ideal curve
pi r^2 (kc/r + kphi) z^n of the run's soil within 5 %, and never above it by more than 5 %. --long adds the slow corners (dt 1e-5 s over 4 s,
1 mm grid)."""
import csv
import json
import math
import os
import subprocess
import sys

scm, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
long_run = "--long" in sys.argv
work = os.path.join(work, "extremes")
os.makedirs(work, exist_ok=True)
scenes = os.path.join(src, "datasets", "scenes")
DRY = json.load(open(os.path.join(src, "datasets", "soils", "dry-sand.json")))


def base_rig():
    s = json.load(open(os.path.join(scenes, "wheel-sinkage-dry-sand.json")))
    s["soil"] = {k: DRY[k] for k in ("name", "n", "kc", "kphi", "c", "phi", "K")}
    s["terrain"]["spacing"] = 0.01
    s["duration"] = 4.0
    s["rig"]["steady_from"] = 3.0
    s["outputs"] = {"png": False, "vdb": False}
    return s


def finite(x, where):
    if isinstance(x, dict):
        for k, v in x.items():
            finite(v, f"{where}.{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            finite(v, f"{where}[{i}]")
    elif isinstance(x, float) and not math.isfinite(x):
        raise AssertionError(f"{where} = {x}")


def finite_csv(path):
    for row in csv.DictReader(open(path)):
        for k, v in row.items():
            try:
                f = float(v)
            except ValueError:
                continue
            if not math.isfinite(f):
                raise AssertionError(f"{path}: {k} = {v}")


def run(name, scene):
    path = os.path.join(work, name + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(work, name)
    p = subprocess.run([scm, "run", path, "--out", out, "--no-plot"], capture_output=True, text=True)
    warnings = [l for l in p.stderr.splitlines() if l.startswith("scm: warning:")]
    if p.returncode != 0:
        raise AssertionError(f"{name}: exit {p.returncode}: {p.stderr.strip()}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    finite(summary, name)
    for f in ("sweep.csv", "rig_series.csv", "series.csv"):
        if os.path.exists(os.path.join(out, f)):
            finite_csv(os.path.join(out, f))
    return out, summary, warnings


def rig_case(name, change, bound_extra=0.0):
    s = base_rig()
    change(s)
    out, summary, warnings = run(name, s)
    W = summary["load"]
    series = list(csv.DictReader(open(os.path.join(out, "rig_series.csv"))))
    fmax = max(max(abs(float(r["vertical_force_N"])), abs(float(r["drawbar_pull_N"]))) for r in series)
    bound = 25.0 * W + bound_extra
    assert fmax <= bound, f"{name}: force {fmax:.4g} N over the bound {bound:.4g} N (W {W:.4g} N)"
    ref = summary["bekker_exact_bstar"]
    err = summary["sinkage"] / ref - 1.0 if ref > 0 else float("inf")
    plausible = abs(err) <= 0.15
    verdict = f"{100 * err:+.1f} % of Bekker (b*)" if plausible else "flagged: " + "; ".join(
        w.split(": ", 3)[-1][:90] for w in warnings)
    assert plausible or warnings, f"{name}: sinkage {summary['sinkage']:.4g} m, {100 * err:+.1f} % from Bekker (b*) " \
                                  f"{ref:.4g} m, and no warning"
    print(f"ok   {name}: W {W:.4g} N, max |F| {fmax:.4g} N (bound {bound:.4g}), sinkage {1e3 * summary['sinkage']:.2f} mm, "
          f"{verdict}")


def soil(**kw):
    def f(s):
        s["soil"].update(kw)
    return f


def rig(**kw):
    def f(s):
        s["rig"].update(kw)
    return f


def both(*fs):
    def f(s):
        for g in fs:
            g(s)
    return f


def friction(s):
    s["options"].update(friction=True, friction_model="janosi", bulldozing=True, centrality="paper")


def spacing(d):
    def f(s):
        s["terrain"]["spacing"] = d
    return f


def dt(v, duration=None):
    def f(s):
        s["dt"] = v
        if duration:
            s["duration"] = duration
            s["rig"]["steady_from"] = 0.75 * duration
    return f


# Bekker's force on the buried arc of a wheel started `depth` deep: an upper bound of the first steps' force.
def buried_force(depth, r=0.15, b=0.1):
    k = DRY["kc"] / b + DRY["kphi"]
    half = math.sqrt(max(0.0, r * r - (r - depth) ** 2))
    return 2.0 * b * k * depth ** DRY["n"] * half


failed = 0
cases = [
    ("base", lambda s: None, 0.0),
    ("grid_10cm", spacing(0.1), 0.0),
    ("grid_2mm", spacing(0.002), 0.0),
    ("soil_n_0.2", soil(n=0.2, kphi=DRY["kphi"] * 0.01 ** 0.9), 0.0),   # kphi scaled to a like pressure at 1 cm
    ("soil_n_2.0", soil(n=2.0, kphi=DRY["kphi"] * 0.01 ** -0.9), 0.0),
    ("soil_phi_0", both(friction, soil(phi=0.0)), 0.0),
    ("soil_phi_60", both(friction, soil(phi=60.0)), 0.0),
    ("soil_c_0", both(friction, soil(c=0.0)), 0.0),
    ("soil_c_100kPa", both(friction, soil(c=100000.0)), 0.0),
    ("load_1N", rig(mass=1.0 / 9.81), 0.0),
    ("load_100kN", rig(mass=100000.0 / 9.81), 0.0),
    ("dt_1e-2", dt(0.01), 0.0),
    ("dt_1e-4", dt(1e-4, 3.0), 0.0),
    ("dropped", rig(start_z=0.25), 0.0),
    ("started_under_surface", rig(start_z=0.10), buried_force(0.05)),
    ("slip_-1", both(friction, rig(slip=-1.0)), 0.0),
    ("slip_0.99", both(friction, rig(slip=0.99)), 0.0),
    ("slip_angle_-1.5rad", both(friction, rig(slip_angle=-1.5)), 0.0),  # the wheel almost sideways
    ("slip_angle_1.5rad", both(friction, rig(slip_angle=1.5)), 0.0),
]
if long_run:
    cases += [("grid_1mm", spacing(0.001), 0.0), ("dt_1e-5", dt(1e-5, 4.0), 0.0)]
for name, change, extra in cases:
    try:
        rig_case(name, change, extra)
    except AssertionError as e:
        print(f"FAIL {e}")
        failed += 1

# The press: the 0.15 m probe pushed 2 cm (prescribed motion), one parameter at a time; its force
# against the ideal curve of the run's soil within 5 %, or a warning.
def press_case(name, d=0.005, soil_change=None, dt_=0.01, start=0.0):
    s = json.load(open(os.path.join(scenes, "probe-press-dry-sand.json")))
    soil_ = {k: DRY[k] for k in ("name", "n", "kc", "kphi", "c", "phi", "K")}
    soil_.update(soil_change or {})
    s["soil"] = soil_
    s["terrain"]["spacing"] = d
    s["outputs"] = {"png": False, "vdb": False}
    s["steps"] = int(round(0.2 / dt_))
    s["dt"] = dt_
    s["bodies"][0]["position"] = [0, 0, -start]  # started `start` under the surface
    out, summary, warnings = run(name, s)
    rows = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
    z = float(rows[-1]["sinkage_m"])
    f = float(rows[-1]["fz_N"])
    fmax = max(abs(float(r["fz_N"])) for r in rows)
    r = 0.075
    ideal = math.pi * r * r * (soil_["kc"] / r + soil_["kphi"]) * z ** soil_["n"]
    err = f / ideal - 1.0
    assert fmax <= 1.05 * ideal, f"{name}: force {fmax:.4g} N over the ideal {ideal:.4g} N at the deepest point"
    assert abs(err) <= 0.05 or warnings, f"{name}: {f:.4g} N at {z:.4g} m against the ideal {ideal:.4g} N " \
                                         f"({100 * err:+.1f} %) and no warning"
    print(f"ok   {name}: {f:.4g} N at {1e3 * z:.1f} mm, {100 * err:+.2f} % of the ideal curve"
          + ("" if abs(err) <= 0.05 else " (flagged: " + warnings[0][:80] + ")"))


presses = [("press_grid_10cm", {"d": 0.1}), ("press_grid_1cm", {"d": 0.01}), ("press_grid_5mm", {}),
           ("press_grid_2.5mm", {"d": 0.0025}),
           ("press_n_0.2", {"soil_change": {"n": 0.2, "kphi": DRY["kphi"] * 0.01 ** 0.9}}),
           ("press_n_2.0", {"soil_change": {"n": 2.0, "kphi": DRY["kphi"] * 0.01 ** -0.9}}),
           ("press_phi_0", {"soil_change": {"phi": 0.0}}), ("press_phi_60", {"soil_change": {"phi": 60.0}}),
           ("press_c_0", {"soil_change": {"c": 0.0}}), ("press_c_100kPa", {"soil_change": {"c": 100000.0}}),
           ("press_dt_1e-4", {"dt_": 1e-4}), ("press_started_under_surface", {"start": 0.01})]
if long_run:
    presses += [("press_grid_1mm", {"d": 0.001}), ("press_dt_1e-5", {"dt_": 1e-5})]
for name, kw in presses:
    try:
        press_case(name, **kw)
    except (AssertionError, KeyError, ValueError) as e:
        print(f"FAIL {name}: {e}")
        failed += 1
sys.exit(1 if failed else 0)

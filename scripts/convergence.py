#!/usr/bin/env python3
"""Convergence of the Bekker wheel's steady sinkage in grid spacing and time step (issue 9).

Runs copies of datasets/scenes/wheel-sinkage-dry-sand.json (dry sand, W 100 N, r 0.15 m,
b 0.1 m, Bekker's assumptions: uniform centrality, no friction, bulldozing, deposition or
erosion; 0.05 m/s) at every spacing x dt of the matrix, each for DURATION s with the steady
window over its last quarter, with `scm run`, and reads each summary.json. Writes

  OUT/convergence.csv   one row per run: d, dt, sinkage, both Bekker references and the errors
                        against them, contact_lost_share, force min/max, trend, us per step
  OUT/convergence.json  the same, and the observed order between successive spacings per dt
  OUT/convergence.png   error against d per dt (log-log), if matplotlib is there (Debian's
                        python3-matplotlib: run with /usr/bin/python3; --replot redraws it)

and prints a Markdown table. The errors are against `bekker_exact` (plate size b = the width)
and `bekker_exact_bstar` (the run's own b*), see docs/model.md.

  python3 scripts/convergence.py --out out/convergence                 # the full matrix (~5 min)
  python3 scripts/convergence.py --out out/c --spacings 0.01 0.005 --dts 0.01 0.001
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import sys

from scm_runs import ROOT, SCENES, load_scene, run_scene

SCENE = os.path.join(SCENES, "wheel-sinkage-dry-sand.json")


def scene_copy(d, dt, duration):
    s = load_scene("wheel-sinkage-dry-sand")
    s["terrain"]["spacing"] = d
    s["dt"] = dt
    s["duration"] = duration
    s["rig"]["steady_from"] = 0.75 * duration
    s["outputs"]["series_every"] = max(1, round(0.01 / dt))
    return s


def run(scm, d, dt, duration, folder):
    s, _, warnings = run_scene(scm, scene_copy(d, dt, duration), folder, f"d{d}-dt{dt}", "convergence")
    case = s["sweep"][0]
    return {
        "d_m": d, "dt_s": dt,
        "sinkage_m": s["sinkage"],
        "bekker_exact_m": s["bekker_exact"], "bekker_exact_bstar_m": s["bekker_exact_bstar"], "bstar_m": s["bstar"],
        "error": s["sinkage"] / s["bekker_exact"] - 1.0,
        "error_bstar": s["sinkage"] / s["bekker_exact_bstar"] - 1.0,
        "contact_lost_share": case["contact_lost_share"],
        "vertical_force_min_N": case["vertical_force_min"], "vertical_force_max_N": case["vertical_force_max"],
        "sinkage_trend_m_per_s": case["sinkage_trend"],
        "us_per_step": 1e6 * s["timing"]["wall_seconds"] / max(1, s["timing"]["steps"]),
        "warnings": warnings,
    }


def orders(rows, key):
    """Observed order log(e1/e2)/log(d1/d2) between successive spacings, per dt."""
    out = {}
    for dt in sorted({r["dt_s"] for r in rows}, reverse=True):
        rs = sorted((r for r in rows if r["dt_s"] == dt), key=lambda r: -r["d_m"])
        out[str(dt)] = [
            math.log(abs(a[key]) / abs(b[key])) / math.log(a["d_m"] / b["d_m"]) if a[key] and b[key] else None
            for a, b in zip(rs, rs[1:])]
    return out


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, key, title in ((axes[0], "error", "against Bekker, b = width"),
                           (axes[1], "error_bstar", "against Bekker, b = the run's b*")):
        for dt in sorted({r["dt_s"] for r in rows}, reverse=True):
            rs = sorted((r for r in rows if r["dt_s"] == dt), key=lambda r: r["d_m"])
            ax.loglog([1e3 * r["d_m"] for r in rs], [100 * abs(r[key]) for r in rs], "o-", label=f"dt {dt:g} s")
        ds = sorted({r["d_m"] for r in rows})
        ref = max(100 * abs(r[key]) for r in rows if r["d_m"] == ds[-1])
        ax.loglog([1e3 * d for d in ds], [ref * d / ds[-1] for d in ds], "k--", lw=0.8, label="order 1")
        ax.set_xlabel("grid spacing d [mm]")
        ax.set_ylabel("|steady sinkage error| [%]")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--spacings", type=float, nargs="*", default=[0.01, 0.005, 0.0025, 0.00125])
    ap.add_argument("--dts", type=float, nargs="*", default=[0.01, 0.001, 0.0001])
    ap.add_argument("--duration", type=float, default=8.0, help="simulated seconds per run; window: last quarter")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once (each on one thread)")
    ap.add_argument("--replot", action="store_true", help="only redraw OUT/convergence.png from OUT/convergence.json")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.replot:
        rows = json.load(open(os.path.join(a.out, "convergence.json")))["runs"]
        sys.exit(0 if plot(rows, os.path.join(a.out, "convergence.png")) else "convergence: no matplotlib "
                 "(Debian's python3-matplotlib: run with /usr/bin/python3)")
    cases = [(d, dt) for dt in a.dts for d in a.spacings]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run, a.scm, d, dt, a.duration, a.out) for d, dt in cases]
        for i, f in enumerate(futures):
            rows.append(f.result())
            if sys.stderr.isatty():
                print(f"\r{i + 1}/{len(cases)} runs", end="", file=sys.stderr, flush=True)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    keys = [k for k in rows[0] if k != "warnings"]
    with open(os.path.join(a.out, "convergence.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys + ["warnings"])
        w.writeheader()
        for r in rows:
            w.writerow({**{k: r[k] for k in keys}, "warnings": len(r["warnings"])})
    summary = {"scene": os.path.relpath(SCENE, ROOT), "duration_s": a.duration, "runs": rows,
               "order": orders(rows, "error"), "order_bstar": orders(rows, "error_bstar")}
    summary["plot"] = "convergence.png" if plot(rows, os.path.join(a.out, "convergence.png")) else None
    json.dump(summary, open(os.path.join(a.out, "convergence.json"), "w"), indent=1)
    print("| d [mm] | dt [s] | sinkage [mm] | vs Bekker (b) | vs Bekker (b*) | steps without contact | F_z min–max [N] | µs/step |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {1e3 * r['d_m']:g} | {r['dt_s']:g} | {1e3 * r['sinkage_m']:.3f} | {100 * r['error']:+.2f} % | "
              f"{100 * r['error_bstar']:+.2f} % | {100 * r['contact_lost_share']:.1f} % | "
              f"{r['vertical_force_min_N']:.1f}–{r['vertical_force_max_N']:.1f} | {r['us_per_step']:.0f} |")
    for name, key in (("b", "order"), ("b*", "order_bstar")):
        for dt, o in summary[key].items():
            print(f"observed order against Bekker ({name}), dt {dt}: " +
                  ", ".join("-" if x is None else f"{x:.2f}" for x in o))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The MuJoCo rover against the built-in tethered rover (docs/model.md, "MuJoCo rover").

Runs datasets/scenes/mujoco-rover-flat-dlr-d.json and its tethered twin (the same scene with
scenario wheel_rig: the same soil, grid, dt, slips, mass, wheels and wheel positions, the
ideal load-equalising suspension of rover-drawbar-dlr-d.json instead of MuJoCo's
rocker-bogie), and writes OUT/comparison.csv and OUT/comparison.json: per slip both drawbar
pulls, their relative difference, the slips the MuJoCo rover found and its wheels' load
spread. --check TOL exits 1 when a pull differs by more than TOL (relative) or a wheel's mean
load by more than 3 % of its share; --plot PNG draws pull against slip for both and the
MuJoCo rover's wheel loads. --steps DT... instead runs mujoco-rover-hill-dlr-d.json at each
step DT [s] and tables whether it finished, its largest wheel load against the load's share
and the share of steps with a wheel off the ground (OUT/steps.csv): the coupling's stable step.

  /usr/bin/python3 scripts/mujoco_rover.py --out out/mujoco-vs-tethered --plot docs/img/mujoco-rover-vs-tethered.png
  /usr/bin/python3 scripts/mujoco_rover.py --out out/mujoco-steps --steps 0.001 0.002 0.005
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scm_runs import ROOT, load_scene, run_scene  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "mujoco-vs-tethered"))
    ap.add_argument("--slips", type=float, nargs="*", help="instead of the scene's")
    ap.add_argument("--threads", type=int, default=0, help="0: all cores")
    ap.add_argument("--load-offset", type=float, help="mujoco.load_offset [m] instead of the scene's")
    ap.add_argument("--aligned-grid", action="store_true",
                    help="the tethered scene's own grid (origin y -0.5 m: every wheel's side wall on a grid line)")
    ap.add_argument("--dt", type=float, help="instead of the scene's [s]")
    ap.add_argument("--check", type=float, help="largest relative pull difference allowed")
    ap.add_argument("--plot", help="PNG of pull against slip and the wheel loads")
    ap.add_argument("--steps", type=float, nargs="+", help="the hill scene at these dt [s] instead")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.steps:
        return step_table(a)
    mj = load_scene("mujoco-rover-flat-dlr-d")
    if a.slips:
        mj["rig"]["slips"] = a.slips
    if a.load_offset is not None:
        mj["mujoco"]["load_offset"] = a.load_offset
    if a.aligned_grid:
        mj["terrain"]["origin"] = [-1.0, -0.5]
    if a.dt:
        mj["dt"] = a.dt
    twin = json.loads(json.dumps(mj))
    twin["scenario"] = "wheel_rig"
    twin["name"] = "tethered-twin"
    del twin["mujoco"]
    runs = {}
    for tag, scene in (("mujoco", mj), ("tethered", twin)):
        print(f"running the {tag} rover ({len(scene['rig']['slips'])} slips) ...", flush=True)
        runs[tag] = run_scene(a.scm, scene, a.out, tag, "mujoco_rover.py", a.threads or os.cpu_count() or 1)[0]
    share = mj["rig"]["mass"] * 9.81 / 6.0
    rows, failed = [], []
    for p, q, c in zip(runs["mujoco"]["sweep"], runs["tethered"]["sweep"], runs["mujoco"]["mujoco"]["cases"]):
        rel = p["drawbar_pull"] / q["drawbar_pull"] - 1.0 if q["drawbar_pull"] != 0 else float("inf")
        loads = [w["vertical_force"] for w in p["wheels"]]
        spread = max(abs(x / share - 1.0) for x in loads)
        rows.append({"slip": p["slip"], "measured_slip": c["measured_slip"], "tethered_pull_N": q["drawbar_pull"],
                     "mujoco_pull_N": p["drawbar_pull"], "relative_difference": rel,
                     "tethered_sinkage_m": q["sinkage"], "mujoco_sinkage_m": p["sinkage"],
                     "wheel_load_spread": spread, "mujoco_pitch_rad": c["pitch"]})
        # Near s = 0 the pull crosses zero: there the difference is judged against the load.
        bad = abs(rel) > a.check if a.check is not None and abs(q["drawbar_pull"]) > 0.05 * 6 * share else (
            a.check is not None and abs(p["drawbar_pull"] - q["drawbar_pull"]) > a.check * 0.05 * 6 * share)
        if bad or (a.check is not None and spread > 0.03):
            failed.append(p["slip"])
    with open(os.path.join(a.out, "comparison.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    json.dump({"rows": rows, "check": a.check, "failed_slips": failed}, open(os.path.join(a.out, "comparison.json"), "w"),
              indent=1)
    print(f"{'slip':>6} {'found':>7} {'tethered [N]':>13} {'MuJoCo [N]':>11} {'diff':>7} {'load spread':>12}")
    for r in rows:
        print(f"{r['slip']:6.2f} {r['measured_slip']:7.4f} {r['tethered_pull_N']:13.2f} {r['mujoco_pull_N']:11.2f} "
              f"{100 * r['relative_difference']:+6.2f}% {100 * r['wheel_load_spread']:11.2f}%")
    if a.plot:
        plot(a.plot, rows, runs["mujoco"], share)
    if failed:
        print(f"mujoco_rover.py: slips {failed} outside the check", file=sys.stderr)
        return 1
    return 0


def step_table(a):
    """The hill scene at each dt: finished or not, the largest wheel load / share, lift-offs."""
    import subprocess
    rows = []
    for dt in a.steps:
        scene = load_scene("mujoco-rover-hill-dlr-d")
        scene["dt"] = dt
        scene["outputs"]["series_every"] = 1
        tag = f"hill-dt{dt:g}"
        path = os.path.join(a.out, tag + ".json")
        json.dump(scene, open(path, "w"))
        out = os.path.join(a.out, "out-" + tag)
        p = subprocess.run([a.scm, "run", path, "--out", out, "--no-plot", "--threads", "1"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        row = {"dt_s": dt, "finished": p.returncode == 0, "max_load_over_share": "", "lift_off_share": "",
               "error": "" if p.returncode == 0 else p.stderr.strip().splitlines()[-1]}
        if p.returncode == 0:
            share = scene["rig"]["mass"] * 9.81 / 6
            series = list(csv.DictReader(open(os.path.join(out, "rover_series.csv"))))
            after = [r for r in series if float(r["time_s"]) > 2 * scene["rig"]["ramp_time"]]
            loads = [[float(r[f"fz{k}_N"]) for k in range(6)] for r in after]
            row["max_load_over_share"] = max(max(x) for x in loads) / share
            row["lift_off_share"] = sum(min(x) <= 0.0 for x in loads) / len(loads)
        rows.append(row)
        print(f"dt {dt:g} s: " + (f"finished, largest wheel load {row['max_load_over_share']:.2f} x its share, "
                                 f"a wheel off the ground in {100 * row['lift_off_share']:.1f} % of the steps"
                                 if row["finished"] else "stopped: " + row["error"]), flush=True)
    with open(os.path.join(a.out, "steps.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return 0


def plot(path, rows, mujoco, share):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    s = [r["slip"] for r in rows]
    axes[0].plot(s, [r["tethered_pull_N"] for r in rows], "o-", label="tethered rover, ideal suspension (wheel_rig)")
    axes[0].plot(s, [r["mujoco_pull_N"] for r in rows], "s--", label="MuJoCo rocker-bogie (mujoco_rover)")
    axes[0].set_xlabel("slip s = 1 - v/(omega r)")
    axes[0].set_ylabel("drawbar pull (tether force) [N]")
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].legend(fontsize=8)
    axes[0].set_title("flat DLR-D, 100 kg, dt 1 ms, 10 mm grid")
    for k in range(6):
        axes[1].plot(s, [p["wheels"][k]["vertical_force"] for p in mujoco["sweep"]], "o-", ms=3,
                     label=f"wheel {k} (x {p0(mujoco, k, 'x_offset'):+.2f}, y {p0(mujoco, k, 'y_offset'):+.2f})")
    axes[1].axhline(share, color="k", lw=0.8, ls=":", label="W/6")
    axes[1].set_xlabel("slip")
    axes[1].set_ylabel("mean wheel load [N]")
    axes[1].set_title("MuJoCo rover: wheel loads (steady window)")
    axes[1].legend(fontsize=7)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def p0(summary, k, key):
    return summary["sweep"][0]["wheels"][k][key]


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Draws DIR/rover.png from DIR/rover_series.csv and DIR/sweep.csv (written by `scm run` for a
mujoco_rover scene): the drawbar pull against slip (several slips) or over time (one), each
wheel's load and sinkage over time, the chassis's pitch and roll, and the path seen from above.
The time panels show the case of the largest slip."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAMES = None  # wheel labels from sweep_wheels.csv offsets


def wheel_labels(out: Path) -> list:
    path = out / "sweep_wheels.csv"
    labels = [f"wheel {k}" for k in range(6)]
    if path.exists():
        for r in csv.DictReader(open(path, newline="")):
            k = int(r["wheel"])
            labels[k] = f"{k} (x {float(r['x_offset_m']):+.2f}, y {float(r['y_offset_m']):+.2f})"
    return labels


def main(out_dir: str) -> None:
    out = Path(out_dir)
    series = list(csv.DictReader(open(out / "rover_series.csv", newline="")))
    sweep = list(csv.DictReader(open(out / "sweep.csv", newline="")))
    slips = sorted({float(r["slip"]) for r in series})
    case = [r for r in series if float(r["slip"]) == slips[-1]]
    t = [float(r["time_s"]) for r in case]
    labels = wheel_labels(out)
    fig, axes = plt.subplots(2, 3, figsize=(16, 8))
    ax = axes[0][0]
    if len(sweep) > 1:
        s = [float(r["slip"]) for r in sweep]
        ax.fill_between(s, [float(r["drawbar_pull_min_N"]) for r in sweep], [float(r["drawbar_pull_max_N"]) for r in sweep],
                        alpha=0.25, label="min-max, steady window")
        ax.plot(s, [float(r["drawbar_pull_N"]) for r in sweep], "o-", label="mean")
        ax.set_xlabel("slip s = 1 - v/(omega r)")
        ax.legend(fontsize=8)
    else:
        key = "tether_force_N" if any(float(r["tether_force_N"]) != 0 for r in case) else None
        if key:
            ax.plot(t, [float(r[key]) for r in case], lw=0.6)
        else:
            ax.plot(t, [sum(float(r[f"fx{k}_N"]) for k in range(6)) for r in case], lw=0.6)
        ax.set_xlabel("time [s]")
    ax.set_ylabel("drawbar pull [N]")
    ax.set_title("drawbar pull")
    for k in range(6):
        axes[0][1].plot(t, [float(r[f"fz{k}_N"]) for r in case], lw=0.6, label=labels[k])
        axes[0][2].plot(t, [1e3 * float(r[f"sinkage{k}_m"]) for r in case], lw=0.6, label=labels[k])
    axes[0][1].set_ylabel("wheel load F_z [N]")
    axes[0][1].set_title(f"wheel loads (slip {slips[-1]:g})")
    axes[0][1].legend(fontsize=7)
    axes[0][2].set_ylabel("sinkage below undisturbed [mm]")
    axes[0][2].set_title("sinkage")
    ax = axes[1][0]
    ax.plot(t, [57.29578 * float(r["pitch_rad"]) for r in case], label="pitch (> 0 nose down)")
    ax.plot(t, [57.29578 * float(r["roll_rad"]) for r in case], label="roll")
    ax.set_ylabel("[deg]")
    ax.set_title("chassis attitude")
    ax.legend(fontsize=8)
    ax = axes[1][1]
    ax.plot(t, [float(r["z_m"]) for r in case])
    ax.set_ylabel("reference point z [m]")
    ax.set_title("height")
    ax = axes[1][2]
    for s in slips:
        rows = [r for r in series if float(r["slip"]) == s]
        ax.plot([float(r["x_m"]) for r in rows], [float(r["y_m"]) for r in rows], label=f"slip {s:g}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("path from above")
    ax.legend(fontsize=8)
    for a in axes.flat[1:]:
        if a is not axes[1][2]:
            a.set_xlabel("time [s]")
    for a in axes.flat:
        a.grid(alpha=0.3)
    fig.suptitle("MuJoCo rocker-bogie rover on scm soil")
    fig.tight_layout()
    fig.savefig(out / "rover.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")

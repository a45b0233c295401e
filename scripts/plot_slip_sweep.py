#!/usr/bin/env python3
"""Draws DIR/sweep.png from DIR/sweep.csv (written by `scm run` for a wheel_rig scene):
drawbar pull, driving torque and sinkage against slip, means with the min-max band over the
steady window. With several wheels (a rover) also DIR/sweep_wheels.png from
DIR/sweep_wheels.csv: each wheel's net pull, rolling resistance and sinkage (below the
undisturbed surface and below the surface it meets) against slip."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir: str) -> None:
    out = Path(out_dir)
    rows = list(csv.DictReader(open(out / "sweep.csv", newline="")))
    slip = [float(r["slip"]) for r in rows]
    panels = [("drawbar_pull", "N", "drawbar pull [N]", 1.0), ("torque", "Nm", "driving torque [N m]", 1.0),
              ("sinkage", "m", "sinkage [mm]", 1000.0)]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (key, unit, label, scale) in zip(axes, panels):
        mean = [scale * float(r[f"{key}_{unit}"]) for r in rows]
        lo = [scale * float(r[f"{key}_min_{unit}"]) for r in rows]
        hi = [scale * float(r[f"{key}_max_{unit}"]) for r in rows]
        ax.fill_between(slip, lo, hi, alpha=0.25, label="min-max, steady window")
        ax.plot(slip, mean, "o-", label="mean")
        ax.set_xlabel("slip s = 1 - v/(omega r)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].legend(fontsize=8)
    wheels = out / "sweep_wheels.csv"
    count = len({r["wheel"] for r in csv.DictReader(open(wheels, newline=""))}) if wheels.exists() else 1
    fig.suptitle("single-wheel rig: slip sweep" if count == 1 else f"{count}-wheel rig (tether force): slip sweep")
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=120)
    plot_wheels(out)


def plot_wheels(out: Path) -> None:
    path = out / "sweep_wheels.csv"
    if not path.exists():
        return
    rows = list(csv.DictReader(open(path, newline="")))
    wheels = sorted({int(r["wheel"]) for r in rows})
    if len(wheels) < 2:
        return
    panels = [("drawbar_pull_N", "net pull [N]", 1.0), ("rolling_resistance_N", "rolling resistance [N]", 1.0),
              ("sinkage_m", "sinkage below undisturbed [mm]", 1000.0),
              ("sinkage_below_met_surface_m", "sinkage below surface met [mm]", 1000.0)]
    fig, axes = plt.subplots(1, 4, figsize=(16, 4))
    for k in wheels:
        mine = [r for r in rows if int(r["wheel"]) == k]
        label = f"wheel {k} (x {float(mine[0]['x_offset_m']):+.2f}, y {float(mine[0]['y_offset_m']):+.2f} m)"
        slip = [float(r["slip"]) for r in mine]
        for ax, (key, title, scale) in zip(axes, panels):
            ax.plot(slip, [scale * float(r[key]) for r in mine], "o-", ms=3, label=label)
    for ax, (_, title, _) in zip(axes, panels):
        ax.set_xlabel("slip")
        ax.set_ylabel(title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("per wheel: steady means")
    fig.tight_layout()
    fig.savefig(out / "sweep_wheels.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_slip_sweep.py OUTPUT_DIR")
    main(sys.argv[1])

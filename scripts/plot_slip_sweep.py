#!/usr/bin/env python3
"""Draws DIR/sweep.png from DIR/sweep.csv (written by `scm run` for a wheel_rig scene):
drawbar pull, driving torque and sinkage against slip, means with the min-max band over the
steady window."""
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
    fig.suptitle("single-wheel rig: slip sweep")
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_slip_sweep.py OUTPUT_DIR")
    main(sys.argv[1])

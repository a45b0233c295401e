#!/usr/bin/env python3
"""Draws the single-wheel comparison with Wong-Reece (docs/model.md) from the CSV that the test
WongReece.ShareSignRiseAndLevellingWithScm writes (into the file SCM_WONG_REECE_CSV names):
drawbar pull and driving torque against slip for scm and Wong-Reece, and both with their
differences swapped out (W-R with the stress peak at the bottom and ground-fixed j; scm without
deposition and bulldozing). Usage: plot_wong_reece.py CSV PNG"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path: str, png: str) -> None:
    rows = list(csv.DictReader(open(path, newline="")))
    slip = [float(r["slip"]) for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, key, unit, label in ((axes[0], "pull", "N", "drawbar pull [N]"), (axes[1], "torque", "Nm", "driving torque [N m]")):
        ax.plot(slip, [float(r[f"scm_{key}_{unit}"]) for r in rows], "o-", label="scm (Janosi-Hanamoto)")
        ax.plot(slip, [float(r[f"wr_{key}_{unit}"]) for r in rows], "s-", label="Wong-Reece")
        ax.plot(slip, [float(r[f"scm_no_deposition_no_bulldozing_{key}_{unit}"]) for r in rows], "o--",
                label="scm, deposition and bulldozing off")
        ax.plot(slip, [float(r[f"wr_peak_at_bottom_ground_j_{key}_{unit}"]) for r in rows], "s--",
                label="W-R, stress peak at the bottom, ground-fixed j")
        ax.set_xlabel("slip")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].legend(fontsize=7)
    fig.suptitle("rigid wheel on dry sand (W 100 N, r 0.15 m, b 0.1 m): scm against Wong-Reece")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_wong_reece.py CSV PNG")
    main(sys.argv[1], sys.argv[2])

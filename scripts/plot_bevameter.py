#!/usr/bin/env python3
"""Draws the bevameter figures from DIR/bevameter_curves.csv (written by `scm run`):
DIR/bevameter.png (force against sinkage beside the ideal Bekker curve, like the paper's
Fig. 9) and DIR/bevameter_error.png (relative force error against sinkage)."""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir: str) -> None:
    out = Path(out_dir)
    curves = defaultdict(lambda: defaultdict(list))
    with open(out / "bevameter_curves.csv", newline="") as f:
        for row in csv.DictReader(f):
            key = (row["method"], row["probe"], float(row["diameter_m"]), float(row["resolution_m"]))
            for col in ("sinkage_m", "force_N", "ideal_force_N", "relative_error"):
                curves[key][col].append(float(row[col]))
    methods = [m for m in ("columns", "rays", "subcell") if any(k[0] == m for k in curves)]
    resolutions = sorted({k[3] for k in curves})
    markers = dict(zip(resolutions, "osd^v<>"))
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colour = {(probe, res): palette[i % len(palette)]
              for i, (probe, res) in enumerate((p, r) for p in ("fine", "paper") for r in resolutions)}

    fig, axes = plt.subplots(1, len(methods), figsize=(5 * len(methods), 4.5), sharey=True, squeeze=False)
    for ax, method in zip(axes[0], methods):
        ideal_done = set()
        for (m, probe, dia, res), c in sorted(curves.items()):
            if m != method:
                continue
            z_mm = [1000 * z for z in c["sinkage_m"]]
            if dia not in ideal_done:
                ax.plot(z_mm, c["ideal_force_N"], "k-", lw=1, label=f"ideal Bekker D={dia:g} m")
                ideal_done.add(dia)
            step = max(1, len(z_mm) // 12)
            ax.plot(z_mm[::step], c["force_N"][::step], markers[res], ms=4, color=colour[(probe, res)],
                    mfc="none" if probe == "paper" else None,
                    label=f"{probe} probe, d={1000 * res:g} mm" if dia == max(k[2] for k in curves) else None)
        ax.set_title(f"footprint: {method}")
        ax.set_xlabel("sinkage [mm]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("probe force [N]")
    axes[0][-1].legend(fontsize=7, loc="upper left")
    fig.suptitle("Bevameter on DLR-A: SCM force against the ideal Bekker curve (cf. paper Fig. 9)")
    fig.tight_layout()
    fig.savefig(out / "bevameter.png", dpi=120)

    fig, axes = plt.subplots(1, len(methods), figsize=(5 * len(methods), 4), sharey=True, squeeze=False)
    for ax, method in zip(axes[0], methods):
        for (m, probe, dia, res), c in sorted(curves.items()):
            if m != method:
                continue
            err = [abs(e) * 100 for e in c["relative_error"]]
            ax.semilogy([1000 * z for z in c["sinkage_m"]], [max(e, 1e-4) for e in err],
                        "-" if probe == "fine" else ":", lw=1, color=colour[(probe, res)], label=f"{probe} D={dia:g} d={1000 * res:g} mm")
        ax.set_title(f"footprint: {method}")
        ax.set_xlabel("sinkage [mm]")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("|F / F_ideal - 1| [%]")
    axes[0][-1].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "bevameter_error.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_bevameter.py OUTPUT_DIR")
    main(sys.argv[1])

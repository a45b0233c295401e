#!/usr/bin/env python3
"""Writes datasets/dem/rover-hill.asc, the base surface of mujoco-rover-hill-dlr-d.json: a
Gaussian hill 0.12 m high (sigma 0.35 m, steepest slope 12 deg) centred at x = 1.0 m,
y = 0.15 m, so that the rover's left wheels climb higher than its right ones (pitch, roll and
load transfer), on an ESRI ASCII grid of 0.05 m cells over x in [-1, 3] m, y in [-1, 1] m."""
import math
import sys
from pathlib import Path

HEIGHT, SIGMA, CX, CY, CELL = 0.12, 0.35, 1.0, 0.15, 0.05
X0, Y0, NX, NY = -1.0, -1.0, 81, 41


def main(path: str) -> None:
    lines = [f"ncols {NX}", f"nrows {NY}", f"xllcenter {X0}", f"yllcenter {Y0}", f"cellsize {CELL}", "NODATA_value -9999"]
    for row in range(NY):  # ESRI ASCII: the first row is the northernmost (largest y)
        y = Y0 + CELL * (NY - 1 - row)
        lines.append(" ".join(f"{HEIGHT * math.exp(-((X0 + CELL * i - CX) ** 2 + (y - CY) ** 2) / (2 * SIGMA ** 2)):.6f}"
                              for i in range(NX)))
    Path(path).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(Path(__file__).resolve().parents[1] / "datasets/dem/rover-hill.asc"))

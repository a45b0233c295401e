#!/usr/bin/env python3
"""Generates datasets/dem/ridge-utm33n.tif, the small GeoTIFF that
datasets/scenes/wheel-on-geotiff.json runs on: 2 m x 2 m at 2 cm pixels (100 x 100, Float32,
DEFLATE), georeferenced in UTM zone 33N (EPSG:32633) with its north-west corner at
E 431000 m, N 4582002 m, heights about 1350 m: a ridge 6 cm high across x = 0.3 m of the
patch, with 5 mm ripples, NODATA -9999 declared (and absent). numpy writes an ESRI ASCII grid,
GDAL's gdal_translate (Debian's gdal-bin) makes the GeoTIFF.

    /usr/bin/python3 scripts/make_geotiff.py [OUT.tif]
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "datasets", "dem",
                                                           "ridge-utm33n.tif")
n, cell = 100, 0.02                      # pixels per side, pixel size [m]
east0, north0 = 431000.0, 4582000.0      # south-west corner [m]
x = (np.arange(n) + 0.5) * cell - 1.0    # pixel centres relative to the patch centre [m]
y = (np.arange(n) + 0.5) * cell - 1.0
X, Y = np.meshgrid(x, y)                 # row 0 = south here
z = 1350.0 + 0.06 * np.exp(-((X - 0.3) / 0.25) ** 2) + 0.005 * np.sin(2 * np.pi * (X + 0.4 * Y) / 0.35)
with tempfile.TemporaryDirectory() as tmp:
    asc = os.path.join(tmp, "ridge.asc")
    with open(asc, "w") as f:
        f.write(f"ncols {n}\nnrows {n}\nxllcorner {east0}\nyllcorner {north0}\ncellsize {cell}\nNODATA_value -9999\n")
        for row in z[::-1]:              # ESRI ASCII: first row north
            f.write(" ".join(f"{v:.5f}" for v in row) + "\n")
    subprocess.run(["gdal_translate", "-q", "-of", "GTiff", "-ot", "Float32", "-a_srs", "EPSG:32633",
                    "-co", "COMPRESS=DEFLATE", asc, out], check=True)
print(out)

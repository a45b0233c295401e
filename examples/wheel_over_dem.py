#!/usr/bin/env python3
"""Drives a wheel over the GeoTIFF ridge (datasets/dem/ridge-utm33n.tif) through scm's Python
API and plots its sinkage: the wheel's forward speed and spin are prescribed (slip 0.2); its
height follows from its weight against the soil's vertical force (mass 10.19 kg, 100 N on
Earth; a damped vertical axle, integrated here in Python). Writes PNG and CSV:

    PYTHONPATH=build/python /usr/bin/python3 examples/wheel_over_dem.py out/wheel-over-dem
"""
import csv
import os
import sys

import numpy as np

import scm

here = os.path.dirname(os.path.abspath(__file__))
data = os.path.join(here, "..", "datasets")
out = sys.argv[1] if len(sys.argv) > 1 else "out/wheel-over-dem"
os.makedirs(out, exist_ok=True)

sim = scm.Simulation(os.path.join(data, "soils", "dry-sand.json"), spacing=0.01, size=(1.8, 0.5), origin=(-0.9, -0.25),
                     dem=os.path.join(data, "dem", "ridge-utm33n.tif"), dem_offset=(-431001, -4582001), dem_z_offset=-1350)
r, mass, g, speed, slip, dt = 0.15, 10.1937, 9.81, 0.1, 0.2, 0.002   # m, kg, m/s^2, m/s, -, s
wheel = sim.add_wheel("wheel", radius=r, width=0.1)
omega = speed / (r * (1 - slip))                                      # rad/s about +y
x, vz, angle = -0.6, 0.0, 0.0
track = np.arange(-0.9, 0.9, 0.005)
profile = sim.heights(track, np.zeros_like(track))                    # the surface before any contact [m]
base = lambda at: float(np.interp(at, track, profile))
z = base(x) + r                                                       # touching the soil
damping = 2 * 0.7 * np.sqrt(mass * 3e4)                               # ~0.7 of critical on a 3e4 N/m soil
rows = []
for k in range(int(1.2 / speed / dt)):
    ground = base(x)
    angle += omega * dt
    sim.set_pose(wheel, (x, 0.0, z), (np.cos(angle / 2), 0.0, np.sin(angle / 2), 0.0))
    sim.set_twist(wheel, (speed, 0.0, vz), (0.0, omega, 0.0))
    sim.step(dt)
    fz = sim.wrench(wheel)["force"][2]
    load = mass * g * min(1.0, k * dt / 0.5)                          # the weight, ramped in over 0.5 s
    vz += dt * (fz - load - damping * vz) / mass                      # semi-implicit Euler
    z += dt * vz
    x += speed * dt
    if k % 25 == 0:
        rows.append((sim.time, x, z, ground, ground - (z - r), fz))
with open(os.path.join(out, "wheel_over_dem.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["time_s", "x_m", "axle_z_m", "ground_m", "sinkage_m", "fz_N"])
    w.writerows(rows)

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
a = np.array(rows)
fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
top.plot(a[:, 1], a[:, 3] * 1e3, label="ground under the axle (GeoTIFF)")
top.plot(a[:, 1], (a[:, 2] - r) * 1e3, label="wheel's lowest point")
top.set_ylabel("height [mm]")
top.legend(fontsize=8)
bottom.plot(a[:, 1], a[:, 4] * 1e3, color="C2")
bottom.set_ylabel("sinkage [mm]")
bottom.set_xlabel("x [m]")
for ax in (top, bottom):
    ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "wheel_over_dem.png"), dpi=120)
steady = a[a[:, 0] > 1.0]
print(f"sinkage {1e3 * steady[:, 4].min():.1f}..{1e3 * steady[:, 4].max():.1f} mm after 1 s; "
      f"vertical force {steady[:, 5].mean():.1f} N mean; {os.path.join(out, 'wheel_over_dem.png')}")

"""scm.Simulation from Python: the C++ API (api/scm/scm.hpp) with numpy arrays.

Run by ctest (python.pytest) with PYTHONPATH=build/python and SCM_SOURCE_DIR.
"""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import scm

SOURCE = os.path.abspath(os.environ.get("SCM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")))
SOIL = os.path.join(SOURCE, "datasets", "soils", "dry-sand.json")


def plate(side=0.1):
    """A square plate 2 cm thick, centred at the body origin, as numpy arrays."""
    h = side / 2
    v = np.array([[x, y, z] for z in (0.0, 0.02) for x, y in ((-h, -h), (h, -h), (h, h), (-h, h))])
    t = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5],
                  [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])
    return v, t


def test_a_plate_from_numpy_arrays_sinks_and_leaves_its_imprint():
    sim = scm.Simulation(SOIL, spacing=0.005, size=(0.4, 0.4), origin=(-0.2, -0.2), deposition=False, erosion=False)
    v, t = plate()
    body = sim.add_body("plate", v, t)
    for k in range(1, 11):  # 1 cm down in 1 mm steps
        sim.set_pose(body, (0.0, 0.0, -0.001 * k))
        sim.set_twist(body, (0.0, 0.0, -0.1))
        sim.step(0.01)
    w = sim.wrench(body)
    assert w["force"].shape == (3,) and w["moment"].shape == (3,)
    soil = scm_soil()
    b = 0.1  # the plate's smaller side = b for a square plate
    bekker = 0.01 ** soil["n"] * (soil["kc"] / b + soil["kphi"]) * 0.1 * 0.1
    assert w["force"][2] == pytest.approx(bekker, rel=0.1)  # Bekker's plate law, within the grid's error
    assert w["area"] == pytest.approx(0.01, rel=0.05) and w["max_sinkage"] == pytest.approx(0.01, abs=1e-4)
    xs = np.array([[0.0, 0.15], [0.02, -0.15]])
    z = sim.heights(xs, np.zeros_like(xs))
    assert z.shape == (2, 2)
    assert z[0, 0] == pytest.approx(-0.01, abs=1e-6) and z[0, 1] == 0.0
    strided = xs.T[0]  # a view with a stride: read as the values it shows, [0.0, 0.02]
    assert sim.heights(strided, np.zeros(2)) == pytest.approx([-0.01, -0.01], abs=1e-6)
    assert sim.time == pytest.approx(0.1)


def test_a_soil_laid_by_a_polygon_carries_the_plate_higher():
    lete = os.path.join(SOURCE, "datasets", "soils", "lete-sand.json")
    forces = []
    for mapped in (False, True):
        sim = scm.Simulation(SOIL, spacing=0.005, size=(0.4, 0.4), origin=(-0.2, -0.2), deposition=False, erosion=False)
        if mapped:
            s = sim.add_soil("lete", lete)
            sim.lay_soil(s, [(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)])
            assert sim.soil_at(0.0, 0.0) == s == 1 and sim.soil_at(0.15, 0.0) == 0
        v, t = plate()
        body = sim.add_body("plate", v, t)
        for k in range(1, 6):
            sim.set_pose(body, (0.0, 0.0, -0.001 * k))
            sim.step(0.01)
        forces.append(sim.wrench(body)["force"][2])
    assert forces[1] > 2 * forces[0]
    with pytest.raises(scm.InputError, match="laySoil.polygon"):
        sim.lay_soil(1, [(0, 0), (1, 0)])


def test_sidewall_bulldozing_pushes_back_on_a_plate_slid_sideways():
    lateral = []
    for sidewall in (False, True):
        sim = scm.Simulation(SOIL, spacing=0.005, size=(0.4, 0.4), origin=(-0.2, -0.2), deposition=False,
                             erosion=False, sidewall_bulldozing=sidewall)
        v, t = plate()
        body = sim.add_body("plate", v, t)
        for k in range(1, 11):  # 1 cm down, then 1 cm along +x
            sim.set_pose(body, (0.0, 0.0, -0.001 * k))
            sim.set_twist(body, (0.0, 0.0, -0.1))
            sim.step(0.01)
        for k in range(1, 11):
            sim.set_pose(body, (0.001 * k, 0.0, -0.01))
            sim.set_twist(body, (0.1, 0.0, 0.0))
            sim.step(0.01)
        lateral.append(sim.wrench(body)["force"][0])
    # The plate's leading face, 1 cm deep, pushes the soil ahead of it: Hegedus' passive pressure
    # D1 (c h + D2 gamma h^2 / 2) over its 0.1 m, a third mobilised after 1 cm (K 0.025 m).
    soil = scm_soil()
    phi = np.radians(soil["phi"])
    xc = np.pi / 4 - phi / 2
    d1 = 1 / np.tan(xc) + np.tan(xc + phi)
    d2 = 1 / np.tan(xc) + np.tan(phi) / np.tan(xc) ** 2
    h = 0.01
    full = d1 * (soil["c"] * h + d2 * soil["unit_weight"] * h * h / 2) * 0.1
    assert lateral[1] - lateral[0] == pytest.approx(-full * (1 - np.exp(-0.01 / soil["K"])), rel=0.05)
    lete = os.path.join(SOURCE, "datasets", "soils", "lete-sand.json")
    with pytest.raises(scm.InputError, match="unit_weight"):
        scm.Simulation(lete, spacing=0.01, size=(0.4, 0.4), sidewall_bulldozing=True)


def scm_soil():
    import json
    return json.load(open(SOIL))


def test_bad_arrays_and_calls_are_refused():
    sim = scm.Simulation(SOIL, spacing=0.01, size=(0.4, 0.4))
    v, t = plate()
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        sim.add_body("p", v[:, :2], t)
    with pytest.raises(ValueError, match="vertex index 99"):
        sim.add_body("p", v, np.where(t == 7, 99, t))
    with pytest.raises(scm.InputError, match="no such body"):
        sim.set_pose(5, (0, 0, 0))
    with pytest.raises(scm.InputError, match="dt"):
        sim.step(-1.0)
    with pytest.raises(ValueError, match="footprint"):
        scm.Simulation(SOIL, spacing=0.01, size=(0.4, 0.4), footprint="exact")
    with pytest.raises(scm.InputError, match="terrain.spacing"):
        scm.Simulation(SOIL, spacing=0.0, size=(0.4, 0.4))


def test_the_dem_example_runs_and_the_wheel_sinks_into_the_ridge(tmp_path):
    script = os.path.join(SOURCE, "examples", "wheel_over_dem.py")
    p = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    rows = [r for r in csv.DictReader(open(tmp_path / "wheel_over_dem.csv")) if float(r["time_s"]) > 1.0]
    sinkage = np.array([float(r["sinkage_m"]) for r in rows])
    fz = np.array([float(r["fz_N"]) for r in rows])
    assert 0.005 < sinkage.min() and sinkage.max() < 0.03  # Bekker's 19.7 mm on the flat, less downhill
    assert fz.mean() == pytest.approx(100.0, rel=0.05)  # the axle carries its weight
    assert (tmp_path / "wheel_over_dem.png").exists()

"""python3 -m scm.sweep on a two-worker LocalCluster (python/scm/sweep.py).

Run by ctest (python.pytest runs this folder) with PYTHONPATH=build/python and SCM_SOURCE_DIR.
"""
import csv
import json
import os
import subprocess
import sys

import pytest

pytest.importorskip("distributed")
import scm  # noqa: E402
from scm import sweep  # noqa: E402

SOURCE = os.path.abspath(os.environ.get("SCM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")))


def spec_file(tmp_path, grid, **extra):
    spec = {"scene": os.path.join(SOURCE, "datasets", "scenes", "wheel-slip-sweep.json"),
            "set": {"terrain.spacing": 0.02, "duration": 2.0, "rig.steady_from": 1.0, "outputs.png": False},
            "grid": grid}
    spec.update(extra)
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(spec))
    return str(path)


def run_sweep(args):
    return subprocess.run([sys.executable, "-m", "scm.sweep"] + args, capture_output=True, text=True, timeout=600)


def test_a_grid_runs_every_case_in_order_and_reports_a_failed_one(tmp_path):
    soils = os.path.join(SOURCE, "datasets", "soils")
    spec = spec_file(tmp_path, {"soil": [os.path.join(soils, "dry-sand.json"), str(tmp_path / "missing-soil.json")],
                                "slip": [0.1, 0.3]})
    out = tmp_path / "out"
    p = run_sweep([spec, "--out", str(out), "--workers", "2"])
    assert p.returncode == 1, p.stderr  # one soil is missing: its cases fail, the others run
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert [int(r["case"]) for r in rows] == [0, 1, 2, 3]
    assert [float(r["slip"]) for r in rows] == [0.1, 0.3, 0.1, 0.3]
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "failed"]
    assert all("missing-soil.json" in r["error"] and "cannot open file" in r["error"] for r in rows[2:])
    assert float(rows[1]["drawbar_pull"]) > float(rows[0]["drawbar_pull"])  # more slip, more pull
    assert (out / "results.png").exists() and json.load(open(out / "results.json"))["axes"] == ["soil", "slip"]
    assert "2 failed" in p.stdout

    # Deterministic per case: the same case scene run directly gives the same numbers.
    direct = scm.run_scene(str(out / "cases" / "001" / "scene.json"), str(tmp_path / "direct"), threads=2)
    assert float(rows[1]["drawbar_pull"]) == pytest.approx(direct["drawbar_pull"], rel=0, abs=0)
    assert float(rows[1]["sinkage"]) == direct["sinkage"]


def test_load_axis_sets_the_rig_mass_from_gravity(tmp_path):
    spec = json.load(open(spec_file(tmp_path, {"load": [50.0, 150.0]})))
    axes, cases = sweep.expand(spec, str(tmp_path / "spec.json"))
    assert axes == ["load"] and len(cases) == 2
    assert [c["scene"]["rig"]["mass"] * 9.81 for c in cases] == pytest.approx([50.0, 150.0])
    assert all(os.path.isabs(c["scene"]["soil"]) for c in cases)


def test_a_bad_spec_is_refused_naming_the_field(tmp_path):
    spec = spec_file(tmp_path, {"slip": [0.1]}, gird={"slip": [0.2]})
    p = run_sweep([spec, "--out", str(tmp_path / "out")])
    assert p.returncode == 2 and "field 'gird'" in p.stderr and "unknown field" in p.stderr
    spec = spec_file(tmp_path, {"bodies.7.mesh.radius": [0.1]})
    p = run_sweep([spec, "--out", str(tmp_path / "out")])
    assert p.returncode == 2 and "bodies.7.mesh.radius" in p.stderr
    spec = spec_file(tmp_path, {"slip": []})
    p = run_sweep([spec, "--out", str(tmp_path / "out")])
    assert p.returncode == 2 and "grid.slip" in p.stderr
    assert not (tmp_path / "out").exists()


def test_a_misspelt_scene_field_fails_its_cases_with_scms_message(tmp_path):
    spec = spec_file(tmp_path, {"rig.sped": [0.1]})
    out = tmp_path / "out"
    p = run_sweep([spec, "--out", str(out), "--workers", "1"])
    assert p.returncode == 1
    row = next(csv.DictReader(open(out / "results.csv")))
    assert row["status"] == "failed" and "rig.sped" in row["error"] and "did you mean 'speed'" in row["error"]


"""scm.run_scene from Python (python/): the contract of issue 11's Python module.

Run by ctest (python.pytest) with PYTHONPATH=build/python, SCM_SOURCE_DIR and SCM_CLI set:
    PYTHONPATH=build/python SCM_SOURCE_DIR=. SCM_CLI=build/scm python3 -m pytest -q tests/python
Every output goes into pytest's temporary folders.
"""
import json
import os
import subprocess

import pytest

import scm

SOURCE = os.path.abspath(os.environ.get("SCM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")))
SCENES = os.path.join(SOURCE, "datasets", "scenes")
SOILS = os.path.join(SOURCE, "datasets", "soils")
# What differs between two runs of one scene: the clocks, the memory and the thread count.
RUN_ONLY = {"timing", "wall_seconds", "memory", "threads"}


def numbers(summary):
    return {k: v for k, v in summary.items() if k not in RUN_ONLY}


def short_wheel(tmp_path, duration=1.5):
    """The shipped sinkage wheel (rig, subcell, deposition off), cut to `duration` seconds."""
    s = json.load(open(os.path.join(SCENES, "wheel-sinkage-dry-sand.json")))
    s["soil"] = os.path.join(SOILS, os.path.basename(s["soil"]))
    s["duration"] = duration
    s["rig"]["steady_from"] = 0.5 * duration
    path = tmp_path / "wheel.json"
    path.write_text(json.dumps(s))
    return str(path)


def test_returns_the_summary_it_writes(tmp_path):
    out = tmp_path / "press"
    summary = scm.run_scene(os.path.join(SCENES, "probe-press-dry-sand.json"), str(out))
    assert summary == json.load(open(out / "summary.json"))
    assert summary["scenario"] == "press" and summary["timing"]["steps"] > 0
    assert summary["bodies"][0]["max_sinkage"] > 0


def test_same_numbers_on_one_and_two_threads(tmp_path):
    scene = short_wheel(tmp_path)
    one = scm.run_scene(scene, str(tmp_path / "t1"), threads=1)
    two = scm.run_scene(scene, str(tmp_path / "t2"), threads=2)
    assert one["threads"] == 1 and two["threads"] == 2
    assert numbers(one) == numbers(two)


def test_same_numbers_as_the_command_line(tmp_path):
    cli = os.environ.get("SCM_CLI")
    if not cli:
        pytest.skip("SCM_CLI (the scm binary) not set")
    scene = short_wheel(tmp_path)
    py = scm.run_scene(scene, str(tmp_path / "py"), threads=1)
    subprocess.run([cli, "run", scene, "--out", str(tmp_path / "cli"), "--threads", "1", "--no-plot"],
                   check=True, stdout=subprocess.DEVNULL)
    assert numbers(py) == numbers(json.load(open(tmp_path / "cli" / "summary.json")))
    for name in ("sweep.csv", "sweep_wheels.csv", "rig_series.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_a_bad_scene_raises_input_error_naming_the_field(tmp_path):
    s = json.load(open(os.path.join(SCENES, "probe-press-dry-sand.json")))
    s["soil"] = os.path.join(SOILS, os.path.basename(s["soil"]))
    s["options"]["erosoin"] = False
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(s))
    with pytest.raises(scm.InputError) as e:
        scm.run_scene(str(path), str(tmp_path / "out"))
    assert "options.erosoin" in str(e.value) and "did you mean 'erosion'" in str(e.value)
    assert str(path) in str(e.value)
    assert not (tmp_path / "out").exists()  # nothing half-written
    assert isinstance(e.value, ValueError)


def test_a_missing_scene_and_bad_arguments_are_refused(tmp_path):
    with pytest.raises(scm.InputError, match="cannot open file"):
        scm.run_scene(str(tmp_path / "none.json"), str(tmp_path / "out"))
    with pytest.raises(ValueError, match="threads"):
        scm.run_scene(os.path.join(SCENES, "probe-press-dry-sand.json"), str(tmp_path / "out"), threads=-1)
    with pytest.raises(TypeError):
        scm.run_scene(os.path.join(SCENES, "probe-press-dry-sand.json"))
    assert not (tmp_path / "out").exists()


def test_run_error_is_an_input_error():
    assert issubclass(scm.RunError, scm.InputError) and issubclass(scm.InputError, ValueError)


def test_the_geotiff_scene_climbs_its_ridge(tmp_path):
    """datasets/scenes/wheel-on-geotiff.json: the rig's axle rises over the GeoTIFF's ridge by
    what the raster says (scripts/make_geotiff.py's formula at the axle's x, y = 0)."""
    import csv
    import math
    out = tmp_path / "geotiff"
    summary = scm.run_scene(os.path.join(SCENES, "wheel-on-geotiff.json"), str(out))
    assert summary["scenario"] == "wheel_rig"
    rows = list(csv.DictReader(open(out / "rig_series.csv")))

    def axle_z(x):
        return min(rows, key=lambda r: abs(float(r["x_m"]) - x))

    def ground(x):
        return 0.06 * math.exp(-((x - 0.3) / 0.25) ** 2) + 0.005 * math.sin(2 * math.pi * x / 0.35)

    a, b = axle_z(-0.3), axle_z(0.3)
    rise = float(b["z_m"]) - float(a["z_m"])
    expected = ground(float(b["x_m"])) - ground(float(a["x_m"]))
    sinkage_change = float(b["sinkage_m"]) - float(a["sinkage_m"])  # sinkage is below the local base
    assert rise == pytest.approx(expected - sinkage_change, abs=2e-3)
    assert expected > 0.04


def test_import_and_run_scene_need_no_numpy(tmp_path):
    """A Python without numpy (a pyenv python3 first on PATH) imports scm and runs a scene; only
    scm.Simulation's arrays need numpy. numpy is made unimportable in a fresh interpreter."""
    scene = short_wheel(tmp_path, duration=0.2)
    code = ("import sys; sys.modules['numpy'] = None; import scm; "
            f"s = scm.run_scene({str(scene)!r}, {str(tmp_path / 'out')!r}); print(s['scenario'])")
    r = subprocess.run([os.sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(scm.__file__))))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "wheel_rig"

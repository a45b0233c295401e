"""Helpers the sweep scripts share (scripts/convergence.py, scripts/tradeoffs.py,
scripts/mujoco_rover.py): a shipped scene loaded with its soil and DEM paths made absolute, and
one `scm run` of a scene dict (on one thread unless asked), returning its summary.json and the
warning lines it printed."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "datasets", "scenes")


def load_scene(name):
    """datasets/scenes/NAME.json with its soil path absolute and no PNG or VDB output."""
    path = os.path.join(SCENES, name + ".json")
    s = json.load(open(path))
    if isinstance(s["soil"], str):
        s["soil"] = os.path.normpath(os.path.join(os.path.dirname(path), s["soil"]))
    base = s.get("terrain", {}).get("base", {})
    if "file" in base:
        base["file"] = os.path.normpath(os.path.join(os.path.dirname(path), base["file"]))
    s["outputs"] = {"png": False, "vdb": False}
    return s


def run_scene(scm, scene, folder, tag, who, threads=1):
    """Writes FOLDER/TAG.json, runs it into FOLDER/out-TAG (on `threads` threads); exits naming
    WHO on failure. Returns (summary, out folder, warning lines)."""
    path = os.path.join(folder, tag + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(folder, "out-" + tag)
    p = subprocess.run([scm, "run", path, "--out", out, "--threads", str(threads), "--no-plot"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"{who}: {path}: scm exited {p.returncode}: {p.stderr}")
    warnings = [line for line in p.stderr.splitlines() if line.startswith("scm: warning:")]
    return json.load(open(os.path.join(out, "summary.json"))), out, warnings

"""Parameter sweeps with Dask: python3 -m scm.sweep SPEC.json --out DIR [--scheduler ADDRESS]

A sweep spec names a base scene, fixed changes to it and a grid of axes; every combination of
the axes' values is a case, run as one Dask task (scm.run_scene in a worker process):

    {"scene": "../scenes/wheel-slip-sweep.json",
     "set":   {"duration": 4.0, "rig.steady_from": 2.5},
     "grid":  {"slip": [0.0, 0.2, 0.4], "load": [60, 100]},
     "figures": ["drawbar_pull", "torque", "sinkage"]}

Axes: "slip" (the rig's one slip), "load" (N: the rig's mass = load / gravity), "soil" (a soil
file, relative to the spec), "spacing" (terrain.spacing, m), "dt" (s), or any scene field as a
dotted path ("rig.speed", "bodies.0.mesh.radius"). Writes DIR/results.csv (one row per case, in
case order: its index, its axis values, status, error, the figures, wall seconds), DIR/results.json
(the spec and the rows), DIR/results.png (the first figure against the first numeric axis, one
line per combination of the others) and each case's scene and outputs under DIR/cases/NNN/. A failed case
is a row with status "failed" and its error, not the end of the sweep; the exit status is 1 if
any case failed. Without --scheduler a LocalCluster of --workers processes (default: the cores)
runs on this machine; docs/sweeps.md says how to start a real cluster.
"""
import argparse
import csv
import itertools
import json
import math
import os
import shutil
import sys
import time

GRAVITY = {"earth": 9.81, "mars": 3.71, "moon": 1.62}  # as io/scene.cpp reads rig.gravity [m/s^2]
DEFAULT_FIGURES = {
    "wheel_rig": ["drawbar_pull", "torque", "sinkage", "vertical_force", "bekker_exact_bstar",
                  "sweep.0.contact_lost_share", "timing.real_time_factor"],
    "press": ["bodies.0.max_sinkage", "bodies.0.final_force.2", "volume.relative_error", "timing.real_time_factor"],
    "bevameter": ["max_force_error", "timing.real_time_factor"],
}


UNITS = {"slip": "", "load": "N", "spacing": "m", "dt": "s", "drawbar_pull": "N", "torque": "N m", "sinkage": "m",
         "vertical_force": "N", "bodies.0.max_sinkage": "m", "bodies.0.final_force.2": "N"}


def label(name):
    unit = UNITS.get(name, "")
    return f"{name} [{unit}]" if unit else name


class SpecError(ValueError):
    pass


def _debian_python_if_needed():
    """Dask comes from Debian (python3-distributed): when this interpreter lacks it and Debian's
    does not, go on under /usr/bin/python3 with the same arguments."""
    try:
        import distributed  # noqa: F401
        return
    except ImportError:
        pass
    debian = "/usr/bin/python3"
    if os.path.exists(debian) and os.path.realpath(sys.executable) != os.path.realpath(debian) \
            and not os.environ.get("SCM_SWEEP_REEXEC"):
        os.environ["SCM_SWEEP_REEXEC"] = "1"
        os.execv(debian, [debian, "-m", "scm.sweep"] + sys.argv[1:])
    sys.exit("scm.sweep: error: Dask is not installed (apt install python3-distributed)")


def _path_parts(path):
    return [int(p) if p.isdigit() else p for p in path.split(".")]


def get_path(obj, path):
    for p in _path_parts(path):
        obj = obj[p]
    return obj


def set_path(obj, path, value, where):
    parts = _path_parts(path)
    for p in parts[:-1]:
        if isinstance(obj, dict) and isinstance(p, str) and p not in obj:
            obj[p] = {}  # an object the scene leaves out (e.g. "outputs"); scm checks the names
        try:
            obj = obj[p]
        except (KeyError, IndexError, TypeError):
            raise SpecError(f"{where}: field '{path}': the scene has no '{p}' on the way there")
    try:
        obj[parts[-1]] = value
    except (IndexError, TypeError):
        raise SpecError(f"{where}: field '{path}': cannot be set in the scene")


def _absolute(path, folder):
    return path if os.path.isabs(path) else os.path.normpath(os.path.join(folder, path))


def absolutise_paths(scene, folder):
    """The case scene is written elsewhere: its file references become absolute."""
    if isinstance(scene.get("soil"), str):
        scene["soil"] = _absolute(scene["soil"], folder)
    base = scene.get("terrain", {}).get("base")
    if isinstance(base, dict) and isinstance(base.get("file"), str):
        base["file"] = _absolute(base["file"], folder)
    for body in scene.get("bodies", []):
        mesh = body.get("mesh", {})
        if isinstance(mesh, dict) and isinstance(mesh.get("path"), str) and mesh["path"]:
            mesh["path"] = _absolute(mesh["path"], folder)


def apply_axis(scene, axis, value, spec_dir, where):
    if axis == "slip":
        set_path(scene, "rig.slips", [value], where)
    elif axis == "load":
        g = scene.get("rig", {}).get("gravity", "earth")
        g = GRAVITY.get(g, None) if isinstance(g, str) else g
        if not isinstance(g, (int, float)) or g <= 0 or not isinstance(value, (int, float)) or value <= 0:
            raise SpecError(f"{where}: axis 'load' = {value!r}: needs a wheel_rig scene and a load > 0 N")
        set_path(scene, "rig.mass", value / g, where)
    elif axis == "soil":
        if not isinstance(value, str):
            raise SpecError(f"{where}: axis 'soil' = {value!r}: expected a soil file path")
        scene["soil"] = _absolute(value, spec_dir)
    elif axis == "spacing":
        set_path(scene, "terrain.spacing", value, where)
    else:
        set_path(scene, axis, value, where)


def read_spec(path):
    try:
        with open(path) as f:
            spec = json.load(f)
    except OSError as e:
        raise SpecError(f"{path}: cannot open file ({e.strerror})")
    except json.JSONDecodeError as e:
        raise SpecError(f"{path}: not JSON: {e}")
    if not isinstance(spec, dict):
        raise SpecError(f"{path}: expected an object")
    known = {"description", "scene", "set", "grid", "figures", "threads"}
    for k in spec:
        if k not in known:
            raise SpecError(f"{path}: field '{k}': unknown field; known here: {', '.join(sorted(known))}")
    if not isinstance(spec.get("scene"), str):
        raise SpecError(f"{path}: field 'scene': required, the base scene file")
    grid = spec.get("grid")
    if not isinstance(grid, dict) or not grid:
        raise SpecError(f"{path}: field 'grid': required, an object of axes, each a non-empty list of values")
    for axis, values in grid.items():
        if not isinstance(values, list) or not values:
            raise SpecError(f"{path}: field 'grid.{axis}' = {json.dumps(values)}: expected a non-empty list")
    if not isinstance(spec.get("set", {}), dict):
        raise SpecError(f"{path}: field 'set': expected an object of scene fields")
    return spec


def expand(spec, spec_path):
    """Every combination of the grid's values, in order (the last axis varies fastest)."""
    spec_dir = os.path.dirname(os.path.abspath(spec_path))
    scene_path = _absolute(spec["scene"], spec_dir)
    try:
        with open(scene_path) as f:
            base = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise SpecError(f"{spec_path}: field 'scene' = {spec['scene']}: cannot read it ({e})")
    absolutise_paths(base, os.path.dirname(scene_path))
    for field, value in spec.get("set", {}).items():
        set_path(base, field, value, f"{spec_path}: set")
    axes = list(spec["grid"])
    cases = []
    for index, values in enumerate(itertools.product(*(spec["grid"][a] for a in axes))):
        scene = json.loads(json.dumps(base))
        point = dict(zip(axes, values))
        for axis, value in point.items():
            apply_axis(scene, axis, value, spec_dir, f"{spec_path}: grid")
        scene["name"] = f"{base.get('name', 'case')}-{index:03d}"
        cases.append({"index": index, "point": point, "scene": scene})
    return axes, cases


def run_case(case, folder, threads):
    """One case, in a worker: its scene file and its outputs under folder/cases/NNN."""
    import scm  # in the worker process
    where = os.path.join(folder, "cases", f"{case['index']:03d}")
    os.makedirs(where, exist_ok=True)
    scene_file = os.path.join(where, "scene.json")
    with open(scene_file, "w") as f:
        json.dump(case["scene"], f, indent=1)
    t0 = time.time()
    try:
        summary = scm.run_scene(scene_file, os.path.join(where, "out"), threads=threads)
        return {"index": case["index"], "status": "ok", "error": "", "summary": summary, "seconds": time.time() - t0}
    except Exception as e:  # a failed case is a row, not the end of the sweep
        return {"index": case["index"], "status": "failed", "error": str(e), "summary": None,
                "seconds": time.time() - t0}


def figure_value(summary, path):
    try:
        v = get_path(summary, path)
    except (KeyError, IndexError, TypeError):
        return ""
    if isinstance(v, dict):  # e.g. the bevameter's max_force_error per method: the largest
        v = max((x for x in v.values() if isinstance(x, (int, float))), default="")
    return v


def write_results(out, spec, axes, cases, results, figures):
    rows = []
    for case, res in zip(cases, results):
        row = {"case": case["index"]}
        row.update(case["point"])
        row.update(status=res["status"], error=res["error"])
        for f in figures:
            row[f] = figure_value(res["summary"], f) if res["summary"] else ""
        row["wall_seconds"] = round(res["seconds"], 3)
        rows.append(row)
    header = ["case"] + axes + ["status", "error"] + figures + ["wall_seconds"]
    tmp = os.path.join(out, ".results.csv.part")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        for r in rows:
            w.writerow({k: json.dumps(v) if isinstance(v, (list, dict)) else v for k, v in r.items()})
    os.replace(tmp, os.path.join(out, "results.csv"))
    with open(os.path.join(out, ".results.json.part"), "w") as f:
        json.dump({"spec": spec, "axes": axes, "figures": figures, "rows": rows}, f, indent=1)
    os.replace(os.path.join(out, ".results.json.part"), os.path.join(out, "results.json"))
    return rows


def plot_results(out, axes, figures, rows):
    """The first figure against the first numeric axis, one line per combination of the others."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return "matplotlib not installed"
    y = figures[0]
    numeric = [a for a in axes if all(isinstance(r[a], (int, float)) for r in rows)]
    if not numeric:
        return "no numeric axis to plot against"
    x_axis = numeric[0]
    lines = {}
    for r in rows:
        if r["status"] != "ok" or not isinstance(r[y], (int, float)) or not isinstance(r[x_axis], (int, float)):
            continue
        key = ", ".join(f"{label(a)} {os.path.basename(str(r[a]))}" for a in axes if a != x_axis) or y
        lines.setdefault(key, []).append((r[x_axis], r[y]))
    if not lines:
        return "nothing to plot"
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for key, pts in lines.items():
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=key)
    ax.set_xlabel(label(x_axis))
    ax.set_ylabel(label(y))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "results.png"), dpi=120)
    plt.close(fig)
    return "ok"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m scm.sweep", description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="sweep spec (JSON)")
    ap.add_argument("--out", required=True, help="output folder (results.csv, results.json, results.png, cases/)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster here)")
    ap.add_argument("--workers", type=int, default=0, help="LocalCluster worker processes (default: the cores)")
    ap.add_argument("--threads", type=int, default=0, help="threads per case (default: the spec's, else 1)")
    args = ap.parse_args(argv)
    try:
        spec = read_spec(args.spec)
        axes, cases = expand(spec, args.spec)
    except SpecError as e:
        print(f"scm.sweep: error: {e}", file=sys.stderr)
        return 2
    threads = args.threads or int(spec.get("threads", 1))
    scenario = cases[0]["scene"].get("scenario", "press")
    figures = spec.get("figures") or DEFAULT_FIGURES.get(scenario, ["timing.real_time_factor"])
    out = os.path.abspath(args.out)
    if os.path.exists(out) and not os.path.exists(os.path.join(out, "results.json")) and os.listdir(out):
        print(f"scm.sweep: error: --out {args.out}: a non-empty folder that holds no sweep; not overwritten",
              file=sys.stderr)
        return 2
    if os.path.exists(os.path.join(out, "cases")):
        shutil.rmtree(os.path.join(out, "cases"))  # a rerun replaces the last sweep's cases
    os.makedirs(out, exist_ok=True)

    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        n = args.workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        futures = client.map(run_case, cases, folder=out, threads=threads, pure=False)
        results = [None] * len(cases)
        tty = sys.stderr.isatty()
        for done, fut in enumerate(as_completed(futures), 1):
            r = fut.result()
            results[r["index"]] = r
            if tty:
                bar = "#" * (30 * done // len(cases))
                print(f"\rsweep [{bar:<30}] {done}/{len(cases)} cases", end="", file=sys.stderr, flush=True)
        if tty:
            print(file=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows = write_results(out, spec, axes, cases, results, figures)
    plot = plot_results(out, axes, figures, rows)
    failed = [r for r in rows if r["status"] != "ok"]
    for r in failed:
        print(f"scm.sweep: case {r['case']} failed: {r['error']}", file=sys.stderr)
    print(f"{len(rows)} cases, {len(failed)} failed: {os.path.join(args.out, 'results.csv')}"
          + ("" if plot == "ok" else f" (plot: {plot})"))
    return 1 if failed else 0


if __name__ == "__main__":
    _debian_python_if_needed()
    sys.exit(main())

#!/usr/bin/env python3
"""What a wheel mesh's resolution, or one option's value, costs and changes: one scene run with
its wheel meshed at several rim segment counts (or with one of its "options" at several values).

For each count N the scene's generated wheel meshes ("mesh": {"type": "wheel", ...}) get
"segments": N; every case runs `scm run SCENE --out DIR --threads T --no-plot`, the cases
interleaved round robin --repeat times (the fastest run's timing is kept: noise on a shared
machine only adds time; the physics are the same in every repeat). From each summary.json:
microseconds per step, the footprint stage's, and the steady drawbar pull [N], sinkage [m]
and torque [N m], with their differences from the finest count. Two counts one apart (540
and 539) show how much a mesh change of no resolution moves the figures: the noise floor.
Writes OUT/mesh_segments.csv and OUT/mesh_segments.json and prints a Markdown table.

  python3 scripts/mesh_segments.py --scene rover-traverse-100m:10 --segments 540 539 360 270 180 \\
      --repeat 2 --threads 1 --out out/mesh-segments

With --option KEY --values V1 V2 ... the scene's "options" get KEY = each value instead (JSON
values: 1e-3, true, "rays"); the differences are from the first value, and the files are
OUT/option_values.csv and .json:

  python3 scripts/mesh_segments.py --scene rover-traverse-100m:10 --option subcell_sagitta \
      --values 1e-4 1e-3 1e-2 --repeat 2 --threads 1 --out out/sagitta

Time nothing while a build or another job shares the cores: the figures are wall time.
"""
import argparse
import csv
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import throughput  # noqa: E402  (scene_copy, run: the same scene copies and timing)

PHYSICS = ["drawbar_pull", "sinkage", "torque"]


def scene_with_segments(name, seconds, folder, n):
    path = throughput.scene_copy(name, seconds, folder, tag=f"-s{n}")
    s = json.load(open(path))
    wheels = [b for b in s.get("bodies", []) if b.get("mesh", {}).get("type") == "wheel"]
    if not wheels:
        sys.exit(f"mesh_segments.py: datasets/scenes/{name}.json: no body with a generated wheel mesh")
    for b in wheels:
        b["mesh"]["segments"] = n
    json.dump(s, open(path, "w"))
    return path


def scene_with_option(name, seconds, folder, key, value, tag):
    path = throughput.scene_copy(name, seconds, folder, tag=f"-o{tag}")
    s = json.load(open(path))
    s.setdefault("options", {})[key] = value
    json.dump(s, open(path, "w"))
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(throughput.ROOT, "build", "scm"))
    ap.add_argument("--scene", default="rover-traverse-100m:10", help="NAME or NAME:SECONDS (datasets/scenes/NAME.json)")
    ap.add_argument("--segments", type=int, nargs="+", default=[540, 539, 360, 270, 180])
    ap.add_argument("--option", help="an options key of the scene: vary it instead of the mesh")
    ap.add_argument("--values", nargs="+", help="with --option: its values (JSON), the first the reference")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.option:
        if not a.values:
            sys.exit("mesh_segments.py: --option needs --values")
        try:
            values = [json.loads(v) for v in a.values]
        except json.JSONDecodeError as e:
            sys.exit(f"mesh_segments.py: --values: not JSON: {e}")
        variants = list(range(len(values)))  # by position: values may repeat or be unhashable
    elif any(n < 3 for n in a.segments):
        sys.exit("mesh_segments.py: --segments: every count must be at least 3")
    else:
        variants = a.segments
    name, _, sec = a.scene.partition(":")
    seconds = float(sec) if sec else None
    path = os.path.join(throughput.ROOT, "datasets", "scenes", name + ".json")
    if not os.path.isfile(path):
        sys.exit(f"mesh_segments.py: --scene: datasets/scenes/{name}.json: no such scene")
    if not a.option and not any(b.get("mesh", {}).get("type") == "wheel" for b in json.load(open(path)).get("bodies", [])):
        sys.exit(f"mesh_segments.py: datasets/scenes/{name}.json: no body with a generated wheel mesh")
    os.makedirs(a.out, exist_ok=True)
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        if a.option:
            scenes = {n: scene_with_option(name, seconds, tmp, a.option, values[n], n) for n in variants}
        else:
            scenes = {n: scene_with_segments(name, seconds, tmp, n) for n in variants}
        label = (lambda n: f"{a.option} {json.dumps(values[n])}") if a.option else (lambda n: f"segments {n}")
        for rep in range(max(1, a.repeat)):
            for n in variants:
                row = throughput.run(a.scm, scenes[n], a.threads, tmp)
                out = os.path.join(tmp, f"out-{os.path.basename(scenes[n])}-{a.threads}")
                s = json.load(open(os.path.join(out, "summary.json")))
                for k in PHYSICS:
                    row[k] = s.get(k)
                runs.setdefault(n, []).append(row)
                print(f"[{rep + 1}/{a.repeat}] {label(n)}: {row['us_per_step']:.1f} us/step", file=sys.stderr)
    finest = 0 if a.option else max(a.segments)
    key = a.option or "segments"
    rows = []
    for n in variants:
        rs = sorted(runs[n], key=lambda r: r["us_per_step"])
        r = {key: values[n] if a.option else n, "variant": n, "threads": a.threads, "repeats": len(rs), "us_per_step": rs[0]["us_per_step"],
             "us_per_step_median": rs[(len(rs) - 1) // 2]["us_per_step"], "footprint_us": rs[0]["footprint_us"]}
        for k in PHYSICS:
            r[k] = rs[0][k]
        rows.append(r)
    ref = next(r for r in rows if r["variant"] == finest)
    for r in rows:
        r["cost_vs_finest"] = r["us_per_step"] / ref["us_per_step"]
        for k in PHYSICS:
            r[k + "_diff_pct"] = 100.0 * (r[k] - ref[k]) / abs(ref[k]) if ref[k] else 0.0
    fields = list(rows[0].keys())
    stem = "option_values" if a.option else "mesh_segments"
    with open(os.path.join(a.out, stem + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    json.dump({"scene": a.scene, "threads": a.threads, "varied": key, "rows": rows},
              open(os.path.join(a.out, stem + ".json"), "w"), indent=1)
    against = json.dumps(values[0]) if a.option else finest
    print(f"| {key} | µs/step (median) | footprint µs/step | step against {against} | drawbar pull [N] | sinkage [mm] | torque [N m] |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        shown = json.dumps(r[key]) if a.option else r[key]
        print(f"| {shown} | {r['us_per_step']:.1f} ({r['us_per_step_median']:.1f}) | {r['footprint_us']:.1f} | "
              f"{r['cost_vs_finest']:.2f} | {r['drawbar_pull']:.3f} ({r['drawbar_pull_diff_pct']:+.3f} %) | "
              f"{1e3 * r['sinkage']:.4f} ({r['sinkage_diff_pct']:+.3f} %) | {r['torque']:.3f} ({r['torque_diff_pct']:+.3f} %) |")


if __name__ == "__main__":
    main()

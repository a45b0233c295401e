#!/usr/bin/env python3
"""Throughput of scm on the issue-8 scenes, from the engine's own per-stage timing.

Runs `scm run SCENE --out DIR --threads N --no-plot` for every scene and thread count and
reads each summary.json: microseconds per step (wall), each stage's share, the real-time
factor, peak RSS and the terrain's bytes per touched node. Writes
OUT/throughput.csv (one row per run) and OUT/throughput.json, and prints a Markdown table.
With --compare BEFORE.json (the throughput.json of another binary, e.g. an older commit
built in its own folder) it also prints the before/after table.

Time nothing while a build or another job shares the cores: the figures are wall time.

  python3 scripts/throughput.py --scm build/scm --out out/after
  python3 scripts/throughput.py --scm ../scm-before/build/scm --out out/before --label before
  python3 scripts/throughput.py --scm build/scm --out out/after --compare out/before/throughput.json

On a shared machine single runs scatter by 20-30 %: --repeat N runs every case N times
(round robin, so a slow minute hits every case alike) and keeps the fastest run (noise
from a shared machine only adds time), with the median and the slowest beside it; --against OLD_SCM runs an older binary's cases interleaved
with this one's and prints the before/after table from the same minutes.

  python3 scripts/throughput.py --scm build/scm --against ../scm-before/build/scm --repeat 5 --out out/ab

--against-options JSON makes 'before' the same scenes with these options changed (run by
--against, or by --scm itself without it): the cost of one switch, interleaved the same way.

  python3 scripts/throughput.py --against-options '{"deposition_room_cap": false}' --repeat 5 --out out/cap

A null value leaves the option out of 'before' (its default, or a binary older than the option):
--against OLD_SCM --against-options '{"subcell_sagitta": null}'.

A scene is NAME or NAME:SECONDS (the run shortened to that simulated time, its steady
window from 60 % of it); names are files in datasets/scenes/.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_SCENES = [
    "bench-wheel-matched-10mm", "bench-wheel-matched-5mm",
    "bench-wheel-full-10mm", "bench-wheel-full-5mm",
    "rover-traverse-100m:10",
]
STAGES = ["pose", "footprint", "contact", "displacement", "deposition", "erosion", "output"]


def scene_copy(name, seconds, folder, options=None, tag=""):
    path = os.path.join(ROOT, "datasets", "scenes", name + ".json")
    s = json.load(open(path))
    s["soil"] = os.path.normpath(os.path.join(os.path.dirname(path), s["soil"]))
    for body in s.get("bodies", []):
        mesh = body.get("mesh", {})
        if "path" in mesh:
            mesh["path"] = os.path.normpath(os.path.join(os.path.dirname(path), mesh["path"]))
    if seconds is not None:
        s["duration"] = seconds
        if "rig" in s:
            s["rig"]["steady_from"] = 0.6 * seconds
    out = s.setdefault("outputs", {})
    out["vdb"] = False
    out["png"] = False
    if options:
        opts = s.setdefault("options", {})
        for k, v in options.items():
            if v is None:
                opts.pop(k, None)  # null: the option left out (its default; a binary older than it)
            else:
                opts[k] = v
    dst = os.path.join(folder, f"{name}-{seconds}{tag}.json")
    json.dump(s, open(dst, "w"))
    return dst


def run(scm, scene, threads, folder):
    out = os.path.join(folder, f"out-{os.path.basename(scene)}-{threads}")
    cmd = [scm, "run", scene, "--out", out, "--threads", str(threads), "--no-plot"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, "summary.json")))
    t = s["timing"]
    steps = max(1, t["steps"])
    row = {
        "steps": t["steps"],
        "us_per_step": 1e6 * t["wall_seconds"] / steps,
        "wall_s": t["wall_seconds"],
        "real_time_factor": t["real_time_factor"],
        "peak_rss_bytes": s.get("memory", {}).get("peak_rss_bytes", 0),
    }
    for k in STAGES:
        row[k + "_us"] = 1e6 * t["stages"].get(k, 0.0) / steps
    terrain = s.get("terrain", {})
    if isinstance(terrain, dict) and "bytes_per_touched_node" in terrain:
        row["bytes_per_touched_node"] = terrain["bytes_per_touched_node"]
        row["touched_nodes"] = terrain.get("touched_nodes", 0)
    return row


def table(rows):
    lines = ["| scene | threads | µs/step | RTF | " + " | ".join(STAGES) + " |",
             "|---|---|---|---|" + "---|" * len(STAGES)]
    for r in rows:
        spread = f" (median {r['us_per_step_median']:.1f}, max {r['us_per_step_max']:.1f})" if r.get("repeats", 1) > 1 else ""
        lines.append(f"| {r['scene']} | {r['threads']} | {r['us_per_step']:.1f}{spread} | {r['real_time_factor']:.3g} | "
                     + " | ".join(f"{r[k + '_us']:.1f}" for k in STAGES) + " |")
    return "\n".join(lines)


def compare(before, after):
    key = lambda r: (r["scene"], r["threads"])
    b = {key(r): r for r in before}
    lines = ["| scene | threads | stage | before µs/step | after µs/step | speed-up |", "|---|---|---|---|---|---|"]
    for r in after:
        o = b.get(key(r))
        if not o:
            continue
        for k in ["us_per_step"] + [s + "_us" for s in STAGES]:
            name = "step" if k == "us_per_step" else k[:-3]
            x, y = o[k], r[k]
            ratio = f"{x / y:.2f}×" if y > 0 else "–"
            lines.append(f"| {r['scene']} | {r['threads']} | {name} | {x:.1f} | {y:.1f} | {ratio} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--label", default="after")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--scenes", nargs="*", default=DEFAULT_SCENES)
    ap.add_argument("--compare")
    ap.add_argument("--against", help="an older scm binary, run interleaved with --scm (label 'before')")
    ap.add_argument("--against-options", metavar="JSON",
                    help="'before' is the scenes with these options (e.g. '{\"deposition_room_cap\": false}'), "
                         "run by --against or by --scm itself: the cost of a switch")
    ap.add_argument("--repeat", type=int, default=1, help="runs per case; the fastest is kept")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    before_options = json.loads(a.against_options) if a.against_options else None
    if before_options is not None and not a.against:
        a.against = a.scm
    binaries = [(a.label, a.scm)] + ([("before", a.against)] if a.against else [])
    runs = {}  # (label, scene, threads) -> rows
    with tempfile.TemporaryDirectory() as tmp:
        scenes = []
        for spec in a.scenes:
            name, _, sec = spec.partition(":")
            seconds = float(sec) if sec else None
            scenes.append((spec, {a.label: scene_copy(name, seconds, tmp),
                                  "before": scene_copy(name, seconds, tmp, before_options, "-before")}))
        for rep in range(max(1, a.repeat)):
            for spec, scene in scenes:
                for n in [int(x) for x in a.threads.split(",")]:
                    for label, scm in binaries:
                        r = run(scm, scene[label], n, tmp)
                        runs.setdefault((label, spec, n), []).append(r)
                        print(f"[{rep + 1}/{a.repeat}] {label} {spec} threads {n}: {r['us_per_step']:.1f} us/step, "
                              f"RTF {r['real_time_factor']:.3g}", file=sys.stderr)
    rows, before = [], []
    for (label, spec, n), rs in runs.items():
        rs = sorted(rs, key=lambda r: r["us_per_step"])
        r = dict(rs[0])  # the fastest run
        r.update({"label": label, "scene": spec, "threads": n, "repeats": len(rs),
                  "us_per_step_median": rs[(len(rs) - 1) // 2]["us_per_step"], "us_per_step_max": rs[-1]["us_per_step"]})
        (before if label == "before" and a.against else rows).append(r)
    fields = ["label", "scene", "threads", "repeats", "steps", "us_per_step", "us_per_step_median", "us_per_step_max",
              "wall_s", "real_time_factor"] + \
             [k + "_us" for k in STAGES] + ["peak_rss_bytes", "touched_nodes", "bytes_per_touched_node"]
    with open(os.path.join(a.out, "throughput.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(before + rows)
    json.dump(rows, open(os.path.join(a.out, "throughput.json"), "w"), indent=1)
    if before:
        json.dump(before, open(os.path.join(a.out, "throughput-before.json"), "w"), indent=1)
        print(table(before))
        print()
    print(table(rows))
    if a.compare or before:
        print()
        print(compare(before if before else json.load(open(a.compare)), rows))


if __name__ == "__main__":
    main()

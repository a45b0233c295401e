#!/usr/bin/env python3
"""Runs every shipped scene with two scm binaries and compares their summary.json.

A before/after check for changes that must not change any number (a restructuring): the
summaries must agree field for field, apart from what measures the run rather than the model
(timing, wall time, memory). Usage:

    python3 scripts/compare_scenes.py OLD_SCM NEW_SCM --out DIR [--threads N] [--skip NAME ...]
        [--old-scenes OLD_CHECKOUT/datasets/scenes] [--reuse-old]

Writes DIR/compare.json (per scene: fields compared, fields that differ, the largest relative
difference) and DIR/compare.md (the same as a table); exit status 1 if any scene differs or fails.
"""
import argparse
import json
import math
import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Keys that measure the run (its speed, memory, where it ran) or name the scene file, not the
# model: left out.
IGNORED = {"scene", "timing", "wall_seconds", "memory", "peak_rss_bytes", "threads", "scm_version", "command"}


def flatten(value, prefix, out):
    if isinstance(value, dict):
        for k, v in value.items():
            if k in IGNORED:
                continue
            flatten(v, f"{prefix}.{k}" if prefix else k, out)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            flatten(v, f"{prefix}[{i}]", out)
    else:
        out[prefix] = value


def run(binary, scene, out, threads):
    cmd = [binary, "run", str(scene), "--out", str(out), "--threads", str(threads), "--force"]
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        return None, time.monotonic() - t0, p.stderr.strip().splitlines()[-1:] or [f"exit {p.returncode}"]
    return json.loads((out / "summary.json").read_text()), time.monotonic() - t0, []


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--out", required=True, type=pathlib.Path)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--skip", nargs="*", default=[], help="scene names (without .json) left out")
    ap.add_argument("--old-scenes", type=pathlib.Path,
                    help="the old binary reads each scene from this folder (a checkout of the old commit's "
                         "datasets/scenes) where the scene files changed with it")
    ap.add_argument("--reuse-old", action="store_true",
                    help="take OLD's summaries from DIR/old/SCENE/ where an earlier comparison left them")
    ap.add_argument("--reuse-new", action="store_true",
                    help="the same for NEW's (DIR/new/SCENE/): compare again without running")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    scenes = sorted(p for p in (ROOT / "datasets" / "scenes").glob("*.json") if p.stem not in args.skip)
    rows, bad = [], 0
    for i, scene in enumerate(scenes):
        print(f"[{i + 1}/{len(scenes)}] {scene.stem}", file=sys.stderr, flush=True)
        kept = args.out / "old" / scene.stem / "summary.json"
        if args.reuse_old and kept.exists():
            a, ta, ea = json.loads(kept.read_text()), 0.0, []
        else:
            old_scene = args.old_scenes / scene.name if args.old_scenes else scene
            a, ta, ea = run(args.old, old_scene, args.out / "old" / scene.stem, args.threads)
        kept_new = args.out / "new" / scene.stem / "summary.json"
        if args.reuse_new and kept_new.exists():
            b, tb, eb = json.loads(kept_new.read_text()), 0.0, []
        else:
            b, tb, eb = run(args.new, scene, args.out / "new" / scene.stem, args.threads)
        row = {"scene": scene.stem, "old_seconds": round(ta, 1), "new_seconds": round(tb, 1)}
        if a is None or b is None:
            row.update(status="failed", error=(ea or eb)[0] if (ea or eb) else "")
            bad += 1
            rows.append(row)
            continue
        fa, fb = {}, {}
        flatten(a, "", fa)
        flatten(b, "", fb)
        differ, worst = [], 0.0
        for k in sorted(set(fa) | set(fb)):
            va, vb = fa.get(k), fb.get(k)
            if va == vb:
                continue
            # An absolute path (the soil file) names the checkout it was read from: compare file names.
            if isinstance(va, str) and isinstance(vb, str) and os.path.isabs(va) and os.path.isabs(vb) \
                    and os.path.basename(va) == os.path.basename(vb):
                continue
            if isinstance(va, (int, float)) and isinstance(vb, (int, float)) and not isinstance(va, bool):
                scale = max(abs(va), abs(vb))
                rel = abs(va - vb) / scale if scale > 0 else 0.0
                worst = max(worst, rel if math.isfinite(rel) else math.inf)
            else:
                worst = math.inf
            differ.append(k)
        row.update(status="identical" if not differ else "differs", fields=len(fa), differing=len(differ),
                   max_relative_difference=worst, first_differences=differ[:8])
        bad += bool(differ)
        rows.append(row)
    (args.out / "compare.json").write_text(json.dumps(rows, indent=2) + "\n")
    lines = ["| scene | summary fields | differing | largest relative difference | old s | new s |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] == "failed":
            lines.append(f"| {r['scene']} | failed: {r['error']} | | | {r['old_seconds']} | {r['new_seconds']} |")
        else:
            lines.append(f"| {r['scene']} | {r['fields']} | {r['differing']} | {r['max_relative_difference']:.3g} |"
                         f" {r['old_seconds']} | {r['new_seconds']} |")
    (args.out / "compare.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

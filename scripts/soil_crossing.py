#!/usr/bin/env python3
"""A wheel crossing from one soil into another (docs/model.md, "Soil maps"): the scene
datasets/scenes/wheel-soil-crossing.json (dry sand, LETE sand from x = 0.4 m), and the same
wheel on each soil alone. Writes OUT/soil_crossing.csv (x against sinkage, per run) and
OUT/soil_crossing.json (each run's sinkage before and after the border, the transition's
width), prints the table docs/model.md quotes and, with --plot PNG, draws sinkage against x.
About 5 s on this machine.

    /usr/bin/python3 scripts/soil_crossing.py --out out/soil-crossing --plot docs/img/soil-crossing.png

--cost N: also what a soil map costs when it lays nothing under the wheel (the crossing scene
with its polygon moved off the terrain: the same numbers as dry sand alone), each run N times
interleaved, the fastest kept: the contact stage and the step in microseconds (1 thread). Time
it on a quiet machine.
"""
import argparse
import copy
import csv
import json
import os

from scm_runs import ROOT, SCENES, load_scene, run_scene

BORDER = 0.4  # [m], the scene's polygon starts here


def series(out):
    rows = list(csv.DictReader(open(os.path.join(out, "rig_series.csv"))))
    return [(float(r["x_m"]), float(r["sinkage_m"]), r["soil"], float(r["other_soil_force_share"])) for r in rows]


def mean(rows, xa, xb):
    v = [z for x, z, _, _ in rows if xa <= x <= xb]
    return sum(v) / len(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--plot", help="PNG to draw")
    ap.add_argument("--cost", type=int, default=0, metavar="N", help="time the map's lookups, N runs each")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    base = load_scene("wheel-soil-crossing")
    lete = os.path.normpath(os.path.join(SCENES, base["soil_map"]["soils"]["lete"]))
    base["soil_map"]["soils"]["lete"] = lete
    alone_dry = copy.deepcopy(base)
    del alone_dry["soil_map"]
    alone_lete = copy.deepcopy(alone_dry)
    alone_lete["soil"] = lete
    runs = {}
    for tag, scene in (("crossing", base), ("dry-sand", alone_dry), ("lete", alone_lete)):
        _, out, _ = run_scene(args.scm, scene, args.out, tag, "soil_crossing")
        runs[tag] = series(out)
    cross = runs["crossing"]
    z_dry, z_lete = mean(runs["dry-sand"], 0.1, 0.3), mean(runs["lete"], 0.6, 0.85)
    x10 = next(x for x, z, _, _ in cross if x > 0.1 and (z_dry - z) / (z_dry - z_lete) >= 0.1)
    x90 = next(x for x, z, _, _ in cross if x > 0.1 and (z_dry - z) / (z_dry - z_lete) >= 0.9)
    spanning = [x for x, _, _, share in cross if share > 0]
    result = {
        "border_x": BORDER,
        "sinkage_dry_sand_alone": z_dry, "sinkage_lete_alone": z_lete,
        "sinkage_crossing_before": mean(cross, 0.1, 0.3), "sinkage_crossing_after": mean(cross, 0.6, 0.85),
        "transition_10_percent_x": x10, "transition_90_percent_x": x90, "transition_width": x90 - x10,
        "footprint_spans_two_soils_from_x": min(spanning), "footprint_spans_two_soils_to_x": max(spanning),
    }
    json.dump(result, open(os.path.join(args.out, "soil_crossing.json"), "w"), indent=1)
    with open(os.path.join(args.out, "soil_crossing.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "x_m", "sinkage_m", "soil", "other_soil_force_share"])
        for tag, rows in runs.items():
            for r in rows:
                w.writerow([tag, *r])
    print("| run | sinkage, x 0.1-0.3 m [mm] | sinkage, x 0.6-0.85 m [mm] |")
    print("|---|---|---|")
    for tag in ("dry-sand", "lete", "crossing"):
        print(f"| {tag} | {1e3 * mean(runs[tag], 0.1, 0.3):.3f} | {1e3 * mean(runs[tag], 0.6, 0.85):.3f} |")
    print(f"transition 10-90 %: x {x10:.3f} to {x90:.3f} m ({1e3 * (x90 - x10):.0f} mm); the footprint spans both soils "
          f"for x {min(spanning):.3f} to {max(spanning):.3f} m")
    if args.cost:
        far = copy.deepcopy(base)
        far["soil_map"]["regions"][0]["polygon"] = [[10, 10], [11, 10], [11, 11], [10, 11]]
        best = {}
        for _ in range(args.cost):
            for tag, scene in (("map-off-terrain", far), ("dry-sand", alone_dry)):
                summary, _, _ = run_scene(args.scm, scene, args.out, "cost-" + tag, "soil_crossing")
                t = summary["timing"]
                step, contact = 1e6 * t["wall_seconds"] / t["steps"], 1e6 * t["stages"]["contact"] / t["steps"]
                old = best.get(tag)
                if old is None or step < old[0]:
                    best[tag] = (step, contact, summary["sweep"][0]["sinkage"])
        assert best["map-off-terrain"][2] == best["dry-sand"][2], best  # the same physics
        print("| run | step [µs] | contact stage [µs] |")
        print("|---|---|---|")
        for tag, (step, contact, _) in best.items():
            print(f"| {tag} | {step:.1f} | {contact:.2f} |")
        result["cost_us_per_step"] = {k: {"step": v[0], "contact": v[1]} for k, v in best.items()}
        json.dump(result, open(os.path.join(args.out, "soil_crossing.json"), "w"), indent=1)
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 3.6))
        for tag, style, label in (("dry-sand", "--", "dry sand alone"), ("lete", ":", "LETE sand alone"),
                                  ("crossing", "-", "dry sand, LETE from x = 0.4 m")):
            rows = [r for r in runs[tag] if r[0] > 0.0]
            ax.plot([r[0] for r in rows], [1e3 * r[1] for r in rows], style, label=label)
        ax.axvline(BORDER, color="grey", lw=0.8)
        ax.axvspan(min(spanning), max(spanning), color="orange", alpha=0.15, label="footprint on both soils")
        ax.set_xlabel("axle x [m]")
        ax.set_ylabel("sinkage [mm]")
        ax.set_title("Bekker wheel r 0.15 m, b 0.1 m, 100 N, zero slip, 5 mm grid")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=110)


if __name__ == "__main__":
    main()

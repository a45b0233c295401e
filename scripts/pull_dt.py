#!/usr/bin/env python3
"""The drawbar pull's dependence on the time step, with the paper's deposition rule and with
deposit capped at the room the body leaves (`deposition_room_cap`, docs/model.md).

The case: the wheel of wheel-slip-sweep.json (r 0.15 m, b 0.1 m, W 100 N, dry sand,
Janosi-Hanamoto, bulldozing, deposition, erosion, 5 mm) at slip 0.2 for 6 s, steady window
from 4 s, at dt 1e-2, 5e-3, 2e-3, 1e-3 and 5e-4 s. Writes OUT/pull_dt.csv and OUT/pull_dt.json
and prints the table docs/model.md quotes. About 30 s on this machine. With --switches, also
the paper's rule at dt 1e-2 and 1e-3 s with one switch changed at a time (deposition off,
erosion off, bulldozing off, uniform centrality), into OUT/pull_dt_switches.csv.

    python3 scripts/pull_dt.py --out out/pull-dt [--switches]
"""
import argparse
import csv
import json
import os

from scm_runs import ROOT, run_scene
from tradeoffs import case_scene

STEPS = [1e-2, 5e-3, 2e-3, 1e-3, 5e-4]


def pull(scm, folder, tag, dt, options):
    """The trade's pull case (scripts/tradeoffs.py) at this dt with these options."""
    summary, _, warnings = run_scene(scm, case_scene("pull", {"dt": dt, "options": options}), folder, tag, "pull_dt")
    return summary["sweep"][0], warnings


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--switches", action="store_true", help="also the one-switch-off pairs")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for cap in (False, True):
        for dt in STEPS:
            c, warnings = pull(args.scm, args.out, f"cap{int(cap)}-dt{dt:g}", dt, {"deposition_room_cap": cap})
            rows.append({"deposition_room_cap": cap, "dt_s": dt, "drawbar_pull_N": c["drawbar_pull"],
                         "torque_Nm": c["torque"], "sinkage_m": c["sinkage"], "bstar_m": c["bstar"],
                         "warnings": len(warnings)})
    with open(os.path.join(args.out, "pull_dt.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    json.dump(rows, open(os.path.join(args.out, "pull_dt.json"), "w"), indent=1)
    print("| dt [s] | pull, paper's rule [N] | pull, room cap [N] | sinkage, paper's rule [mm] | sinkage, room cap [mm] |")
    print("|---|---|---|---|---|")
    by = {(r["deposition_room_cap"], r["dt_s"]): r for r in rows}
    for dt in STEPS:
        a, b = by[(False, dt)], by[(True, dt)]
        print(f"| {dt:g} | {a['drawbar_pull_N']:.2f} | {b['drawbar_pull_N']:.2f} | {1e3 * a['sinkage_m']:.2f} | "
              f"{1e3 * b['sinkage_m']:.2f} |")
    if args.switches:
        changes = [("deposition off", {"deposition": False}), ("erosion off", {"erosion": False}),
                   ("bulldozing off", {"bulldozing": False}), ("uniform centrality", {"centrality": "uniform"})]
        out = []
        print("\n| paper's rule, one switch changed | pull at dt 1e-2 s [N] | pull at dt 1e-3 s [N] |\n|---|---|---|")
        for name, change in changes:
            p = [pull(args.scm, args.out, name.replace(" ", "-") + f"-dt{dt:g}", dt,
                      {**change, "deposition_room_cap": False})[0]["drawbar_pull"]
                 for dt in (1e-2, 1e-3)]
            out.append({"change": name, "pull_dt_1e-2_N": p[0], "pull_dt_1e-3_N": p[1]})
            print(f"| {name} | {p[0]:.2f} | {p[1]:.2f} |")
        with open(os.path.join(args.out, "pull_dt_switches.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(out[0].keys()))
            w.writeheader()
            w.writerows(out)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The speed/accuracy trade (issue 9): every costly switch of the model, measured.

Three cases with references, each run over two full matrices, with `scm run` on one thread:
every combination of the cheap switches at 5 mm and dt 1e-2 s (footprint: traced, rays, the
paper's columns, the sampled lattice at 2 and 8 samples x centrality: the scene's, the other x
the soil after lowering: deposition and erosion, erosion off, both off, erosion capped at 5
passes, the paper's deposition rule), and every combination of footprint (rays, traced,
lattice 4) x grid spacing (10, 5, 2.5 mm) x dt (1e-2, 1e-3 s); between them the switches
whose error depends on grid or step (no deposition, the paper's rule) at other grids and steps:

  bevameter  the 0.15 m probe of probe-press-dry-sand.json pushed 2 cm into dry sand: its
             force against the ideal curve pi r^2 (kc/r + kphi) z^n
  bekker     the Bekker wheel of wheel-sinkage-dry-sand.json (Bekker's assumptions) for 8 s:
             its steady sinkage against Bekker's with the run's own b* (bekker_exact_bstar)
  pull       the wheel of wheel-slip-sweep.json at slip 0.2 (Janosi-Hanamoto, bulldozing,
             deposition, erosion) for 6 s: its steady drawbar pull against the same case at
             the finest setting (2.5 mm, dt 1e-3 s)

Cost is the engine's own timing: the stages' seconds (summary.json timing.stages, summed; the
run's set-up left out) per simulated second, in ms (1000 / the real-time factor), since the
settings differ in dt; per step beside it. Writes OUT/tradeoffs.csv,
OUT/tradeoffs.json and OUT/tradeoffs.png (error against cost, one point per setting,
the Pareto front drawn and named; needs Debian's python3-matplotlib: run with /usr/bin/python3), and
with --doc FILE the Markdown page (docs/tradeoffs.md) from these results.

  /usr/bin/python3 scripts/tradeoffs.py --out out/tradeoffs --doc docs/tradeoffs.md --repeat 3   # ~12 min
  /usr/bin/python3 scripts/tradeoffs.py --out out/tradeoffs --replot --doc docs/tradeoffs.md

Time nothing else beside it: one run at a time (--jobs 1), each on one thread.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import sys

from scm_runs import ROOT, load_scene, run_scene

# name, what it changes (applied to a scene's "options", top level and terrain), per case.
#
# Two full matrices. The cheap switches, every combination, at the baseline grid and step (5 mm,
# dt 1e-2 s): footprint (with the sampled lattice's samples) x centrality x what the soil does
# after the lowering (deposition, erosion, their caps). And the three that cost most, every
# combination: footprint x grid spacing x dt. A setting that does not apply to a case (erosion
# on a case without it) is the same scene, run once.
SWITCH_FOOTPRINTS = [("traced", "sub-cell traced", {}), ("rays", "rays", {"footprint": "rays"}),
                     ("columns", "columns (the paper's)", {"footprint": "columns"}),
                     ("lattice-2", "sub-cell sampled lattice, 2 samples", {"subcell_traced": False, "subcell_samples": 2}),
                     ("lattice-8", "sub-cell sampled lattice, 8 samples", {"subcell_traced": False, "subcell_samples": 8})]
SWITCH_CENTRALITY = [("own", "", False), ("flip", "the other centrality (paper <-> uniform)", True)]
SWITCH_SOIL = [("full", "", {}),
               ("no-erosion", "erosion off", {"erosion": False}),
               ("no-deposition", "deposition and erosion off", {"deposition": False, "erosion": False}),
               ("erosion-cap-5", "erosion: at most 5 passes a step", {"erosion_max_iterations": 5}),
               ("paper-rule", "deposition: the paper's rule (no room cap)", {"deposition_room_cap": False})]
# The one-switch settings keep short names (the page's text names them).
SHORT = {("traced", "own", "full"): "baseline", ("rays", "own", "full"): "rays",
         ("columns", "own", "full"): "columns", ("lattice-2", "own", "full"): "lattice-2",
         ("lattice-8", "own", "full"): "lattice-8", ("traced", "flip", "full"): "centrality-flip",
         ("traced", "own", "no-erosion"): "no-erosion", ("traced", "own", "no-deposition"): "no-deposition",
         ("traced", "own", "erosion-cap-5"): "erosion-cap-5", ("traced", "own", "paper-rule"): "paper-rule"}
SWITCHES = []
for fname, fdesc, fopt in SWITCH_FOOTPRINTS:
    for cname, cdesc, flip in SWITCH_CENTRALITY:
        for sname, sdesc, sopt in SWITCH_SOIL:
            name = SHORT.get((fname, cname, sname), f"{fname}-{cname}-{sname}")
            what = ", ".join(x for x in (fdesc, cdesc, sdesc) if x)
            if name == "baseline":
                what = "5 mm, dt 0.01 s, " + what
            change = {"options": {**fopt, **sopt}}
            if flip:
                change["flip_centrality"] = True
            SWITCHES.append((name, what, change))
# Beyond the baseline's grid and step: the switches whose error depends on them.
EXTRAS = [
    ("no-deposition-dt-1e-3", "deposition and erosion off, dt 1e-3 s",
     {"options": {"deposition": False, "erosion": False}, "dt": 0.001}),
    ("paper-rule-dt-1e-3", "deposition: the paper's rule, dt 1e-3 s",
     {"options": {"deposition_room_cap": False}, "dt": 0.001}),
    ("paper-rule-10mm", "deposition: the paper's rule, 10 mm",
     {"options": {"deposition_room_cap": False}, "spacing": 0.01}),
    ("paper-rule-2.5mm-dt-1e-3", "deposition: the paper's rule, 2.5 mm, dt 1e-3 s",
     {"options": {"deposition_room_cap": False}, "spacing": 0.0025, "dt": 0.001}),
]
FOOTPRINTS = [("rays", "rays", {"footprint": "rays"}), ("traced", "sub-cell traced", {}),
              ("lattice-4", "sub-cell lattice 4", {"subcell_traced": False, "subcell_samples": 4})]
MATRIX = []
for fname, fdesc, fopt in FOOTPRINTS:
    for d in (0.01, 0.005, 0.0025):
        for dt in (0.01, 0.001):
            if fname == "traced" and d == 0.005 and dt == 0.01:
                continue  # the baseline
            MATRIX.append((f"{fname}-{1e3 * d:g}mm-dt{dt:g}", f"{fdesc}, {1e3 * d:g} mm, dt {dt:g} s",
                           {"options": dict(fopt), "spacing": d, "dt": dt}))
SETTINGS = SWITCHES + EXTRAS + MATRIX
REFERENCE_PULL = {"spacing": 0.0025, "dt": 0.001}
SAME_AS_REFERENCE = ("pull", "traced-2.5mm-dt0.001")  # the matrix's run of the pull's reference setting


def case_scene(case, change):
    if case == "bevameter":
        s = load_scene("probe-press-dry-sand")
    elif case == "bekker":
        s = load_scene("wheel-sinkage-dry-sand")
        s["duration"] = 8.0
        s["rig"]["steady_from"] = 6.0
    else:
        s = load_scene("wheel-slip-sweep")
        s["rig"]["slips"] = [0.2]
        s["duration"] = 6.0
        s["rig"]["steady_from"] = 4.0
    s["terrain"]["spacing"] = change.get("spacing", s["terrain"]["spacing"])
    if "dt" in change:
        if case == "bevameter":  # prescribed motion: the same 2 cm in steps of dt
            s["steps"] = int(round(s["steps"] * s["dt"] / change["dt"]))
        s["dt"] = change["dt"]
        if "rig" in s:
            s["outputs"]["series_every"] = max(1, round(0.01 / change["dt"]))
    s["options"].update(change.get("options", {}))
    if change.get("flip_centrality"):
        s["options"]["centrality"] = "uniform" if s["options"].get("centrality", "paper") == "paper" else "paper"
    return s


def scene_key(s):
    """The scene as the engine sees it: switches that do not apply dropped, defaults made explicit."""
    s = json.loads(json.dumps(s))
    o = s.setdefault("options", {})
    o["deposition"] = o.get("deposition", True)
    o["erosion"] = o.get("erosion", True)
    if not o["deposition"]:
        o.pop("deposition_room_cap", None)
    if not o["erosion"]:
        o.pop("erosion_max_iterations", None)
    return json.dumps(s, sort_keys=True)


def run(scm, case, name, change, folder):
    s = case_scene(case, change)
    summary, out, warnings = run_scene(scm, s, folder, f"{case}-{name}", "tradeoffs")
    t = summary["timing"]
    # The stages' time per step: the step's cost without the run's set-up (scene, mesh, terrain),
    # which a 20-step press would otherwise be dominated by.
    # Compared across dt, what counts is the cost per simulated second (1 / the real-time factor).
    row = {"case": case, "setting": name, "us_per_step": 1e6 * sum(t["stages"].values()) / max(1, t["steps"]),
           "cost": 1e3 * sum(t["stages"].values()) / max(1e-12, t["simulated_seconds"]),
           "warnings": warnings}
    if case == "bevameter":
        rows = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
        last = rows[-1]
        z, f = float(last["sinkage_m"]), float(last["fz_N"])
        soil = json.load(open(s["soil"]))
        r = 0.075
        ideal = math.pi * r * r * (soil["kc"] / r + soil["kphi"]) * z ** soil["n"]
        row.update(value=f, reference=ideal, error=f / ideal - 1.0, quantity="probe force at 2 cm [N]")
    elif case == "bekker":
        row.update(value=summary["sinkage"], reference=summary["bekker_exact_bstar"],
                   error=summary["sinkage"] / summary["bekker_exact_bstar"] - 1.0, quantity="steady sinkage [m]")
    else:
        row.update(value=summary["drawbar_pull"], quantity="steady drawbar pull at slip 0.2 [N]")
    return row


def run_best(scm, case, name, change, folder, repeat):
    """run() `repeat` times: the cheapest run's cost; the value must be the same every time."""
    best = None
    for _ in range(max(1, repeat)):
        r = run(scm, case, name, change, folder)
        if best is not None and r["value"] != best["value"]:
            raise SystemExit(f"tradeoffs: {case} {name}: {r['value']!r} then {best['value']!r}: not deterministic")
        if best is None or r["cost"] < best["cost"]:
            best = r
    return best


def pareto(rows):
    """The settings no other setting beats in both cost and |error|."""
    front = []
    for r in rows:
        if not any(o is not r and o["cost"] <= r["cost"] and abs(o["error"]) <= abs(r["error"])
                   and (o["cost"] < r["cost"] or abs(o["error"]) < abs(r["error"])) for o in rows):
            front.append(r)
    return sorted(front, key=lambda r: r["cost"])


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    cases = ["bevameter", "bekker", "pull"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for ax, case in zip(axes, cases):
        rs = [r for r in rows if r["case"] == case and r["setting"] != "reference"  # the reference: error 0 by definition
              and (case, r["setting"]) != SAME_AS_REFERENCE]
        front = pareto([r for r in rs if not r["warnings"]])
        for r in rs:
            e = max(100 * abs(r["error"]), 1e-3)
            ax.loglog(r["cost"], e, "o", ms=4, color="C1" if r["warnings"] else "C0", alpha=0.7)
        for r in front:  # only the front is named: the table has every point
            e = max(100 * abs(r["error"]), 1e-3)
            ax.annotate(r["setting"], (r["cost"], e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.loglog([r["cost"] for r in front], [max(100 * abs(r["error"]), 1e-3) for r in front], "k--", lw=0.8)
        ax.set_xlabel("cost [ms of compute per simulated s, 1 thread]")
        ax.set_ylabel("|error| [%]")
        ax.set_title({"bevameter": "bevameter: force vs ideal curve", "bekker": "wheel: sinkage vs Bekker (b*)",
                      "pull": "rig: pull vs finest setting"}[case])
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return True


# The pull at four grids and steps, with the room cap (the default) and with the paper's rule.
PULL_SET = (("traced-10mm-dt0.01", "10 mm, dt 1e-2 s"), ("baseline", "5 mm, dt 1e-2 s"),
            ("traced-5mm-dt0.001", "5 mm, dt 1e-3 s"), ("traced-2.5mm-dt0.001", "2.5 mm, dt 1e-3 s"))
PAPER_SET = (("paper-rule-10mm", "10 mm, dt 1e-2 s"), ("paper-rule", "5 mm, dt 1e-2 s"),
             ("paper-rule-dt-1e-3", "5 mm, dt 1e-3 s"), ("paper-rule-2.5mm-dt-1e-3", "2.5 mm, dt 1e-3 s"))


def spread(by, names):
    """'within X % of their mean' over the pull runs named (those present)."""
    v = [by[("pull", n)]["value"] for n in names if ("pull", n) in by]
    if not v:
        return "not measured"
    mean = sum(v) / len(v)
    return f"all within {100 * max(abs(x / mean - 1) for x in v):.1f} % of their mean {mean:.2f} N"


def doc(rows, path, image):
    described = {n: d for n, d, _ in SETTINGS}
    lines = [
        "# The speed/accuracy trade",
        "",
        "Generated by `scripts/tradeoffs.py` (do not edit by hand; rerun it after a change:",
        "`/usr/bin/python3 scripts/tradeoffs.py --out out/tradeoffs --doc docs/tradeoffs.md --repeat 3`, about",
        "12 minutes on this machine, one run at a time on one thread). Every costly part of the model is a scene switch",
        "(`docs/scenes.md`). Two full matrices: every combination of the cheap switches (footprint and the",
        "sampled lattice's samples × centrality × deposition / erosion / their caps) at the baseline grid and",
        "step, and every combination of the three that cost most (footprint × grid × dt); between them the",
        "switches whose error depends on the grid or the step, at other grids and steps. Three cases with",
        "references:",
        "",
        "- **bevameter**: the 0.15 m probe of `probe-press-dry-sand.json` pushed 2 cm into dry sand; error of its",
        "  force against the ideal curve `π r² (kc/r + kphi) z^n`.",
        "- **bekker**: the wheel of `wheel-sinkage-dry-sand.json` (Bekker's assumptions: uniform centrality, no",
        "  friction, bulldozing, deposition or erosion) for 8 s; error of its steady sinkage against Bekker's",
        "  with the run's own plate size b* (`bekker_exact_bstar`, `docs/model.md`).",
        "- **pull**: the wheel of `wheel-slip-sweep.json` at slip 0.2 (Janosi–Hanamoto, bulldozing, deposition,",
        "  erosion) for 6 s; error of its steady drawbar pull against the same case at 2.5 mm and dt 1e-3 s.",
        "",
        "Baseline: 5 mm grid, dt 0.01 s, the traced sub-cell footprint, each scene's own centrality (paper for",
        "the bevameter and the pull, uniform for the Bekker wheel), deposition and erosion as the scene has them,",
        "erosion capped at 50 passes a step. Cost: the stages' time per step from the engine's own timing",
        "(`summary.json` `timing.stages`, summed: set-up left out), one thread, on the machine that",
        "generated the page (2 cores, one run at a time, the cheapest of `--repeat` runs); a setting that does not apply to a case (erosion on a case",
        "without it) is the same scene as another and is run once. A run that warned (`scm: warning:`) is marked ⚠.",
        "",
        "Cost in ms of compute per simulated second (1000 / the real-time factor; µs per step in brackets).",
        "",
        "| setting | bevameter: cost | error | bekker: cost | error | pull: cost | error |",
        "|---|---|---|---|---|---|---|",
    ]
    by = {(r["case"], r["setting"]): r for r in rows}
    groups = {SWITCHES[0][0]: "**Every combination of the cheap switches** (5 mm, dt 0.01 s)",
              EXTRAS[0][0]: "**Switches whose error depends on the grid or the step**",
              MATRIX[0][0]: "**Every combination of footprint, grid and dt**"}
    for name, _, _ in SETTINGS:
        if name in groups:
            lines.append(f"| {groups[name]} | | | | | | |")
        cells = []
        for case in ("bevameter", "bekker", "pull"):
            r = by.get((case, name))
            if r is None:
                cells += ["–", "–"]
                continue
            cells += [f"{r['cost']:.0f} ({r['us_per_step']:.0f})",
                      ("the reference" if (case, name) == SAME_AS_REFERENCE else f"{100 * r['error']:+.2f} %")
                      + (" ⚠" if r["warnings"] else "")]
        lines.append(f"| {described[name]} | " + " | ".join(cells) + " |")
    ref = by.get(("pull", "reference"))
    if ref:
        lines += ["", f"The pull's reference (2.5 mm, dt 1e-3 s): {ref['value']:.2f} N at {ref['cost']:.0f} ms per "
                      f"simulated second ({ref['us_per_step']:.0f} µs per step)."]
    lines += ["", f"![error against cost, one point per setting; dashed: the Pareto front of the runs that did not "
                  f"warn]({image})", "",
              "## Which switches to pick", "",
              "The cheapest setting of the table within each bar (runs that warned left out), then the Pareto front.",
              "A setting can land near its reference by errors that cancel at this one grid and step (the whole-cell",
              "`rays` footprint for the wheel's sinkage; the other centrality, a different model, for the pull at",
              "5 mm and dt 0.01 s); the convergence study in `docs/model.md` says which ones converge.",
              ""]
    for case, what in (("bevameter", "a pressed plate or probe"), ("bekker", "a rolling wheel's sinkage"),
                       ("pull", "a driven wheel's drawbar pull")):
        rs = [r for r in rows if r["case"] == case and r["setting"] != "reference" and not r["warnings"]
              and (case, r["setting"]) != SAME_AS_REFERENCE]
        front = pareto(rs)
        for bar in (0.05, 0.01, 0.002):
            ok = [r for r in rs if abs(r["error"]) <= bar]
            if ok:
                best = min(ok, key=lambda r: r["cost"])
                lines.append(f"- {what}, within {100 * bar:g} %: **{described[best['setting']]}** "
                             f"({best['cost']:.0f} ms per simulated s, {100 * best['error']:+.2f} %).")
            else:
                lines.append(f"- {what}, within {100 * bar:g} %: none of these settings; the best is "
                             f"{described[min(rs, key=lambda r: abs(r['error']))['setting']]}.")
        lines.append(f"  Pareto front: " + "; ".join(f"{described[r['setting']]} ({r['cost']:.0f} ms, "
                                                       f"{100 * r['error']:+.2f} %)" for r in front) + ".")
    lines += ["", "Read with the convergence study in `docs/model.md`: the wheel's error at dt 0.01 s has a floor",
              "set by the step (about 1 %), which only a smaller dt lowers. The pull's reference is not itself",
              "converged, in d (the traced footprint at dt 1e-3 s: " + ", ".join(
                  f"{100 * by[('pull', f'traced-{g}mm-dt0.001')]['error']:+.0f} % at {g} mm"
                  for g in ("10", "5") if ('pull', f'traced-{g}mm-dt0.001') in by) + " against 2.5 mm).",
              "With the room cap (the default) it depends little on dt: at 5 mm, traced, it changes by "
              + (f"{100 * (by[('pull', 'traced-5mm-dt0.001')]['value'] / by[('pull', 'baseline')]['value'] - 1):+.0f} % "
                 f"from dt 1e-2 to 1e-3 s with deposition, by "
                 f"{100 * (by[('pull', 'no-deposition-dt-1e-3')]['value'] / by[('pull', 'no-deposition')]['value'] - 1):+.0f} % "
                 "without" if ('pull', 'no-deposition-dt-1e-3') in by and ('pull', 'traced-5mm-dt0.001') in by else "")
              + (f", and deposition and erosion carry {100 * (1 - by[('pull', 'no-deposition')]['value'] / by[('pull', 'baseline')]['value']):.0f} % "
                 "of the pull at this slip (`no-deposition`)" if ('pull', 'no-deposition') in by else "")
              + ". Over grid and step the",
              "traced pull is " + ", ".join(f"{by[('pull', k)]['value']:.2f} N ({w})" for k, w in PULL_SET if ('pull', k) in by)
              + ": " + spread(by, [k for k, _ in PULL_SET]) + ". With the paper's deposition rule (`deposition_room_cap`",
              "false), which lets one step's deposit fill a border node past the room the body leaves (`docs/model.md`,",
              "\"Deposit no higher than the room\"), the same four settings give "
              + ", ".join(f"{by[('pull', k)]['value']:.2f} N" for k, _ in PAPER_SET if ('pull', k) in by)
              + ": " + spread(by, [k for k, _ in PAPER_SET]) + ". Its errors in the table are against the room cap at",
              "2.5 mm and dt 1e-3 s, a different model. With the paper's rule, measure the pull at the dt and grid",
              "the application runs at; with the cap, 10 mm and dt 1e-2 s give the pull of the finest setting to",
              "within that spread.", ""]
    open(path, "w").write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scm", default=os.path.join(ROOT, "build", "scm"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--doc", help="write the Markdown page here (e.g. docs/tradeoffs.md)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at once (2 halves the time, but the cores are then shared)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run each setting this many times and keep the cheapest (the host's noise is one-sided)")
    ap.add_argument("--replot", action="store_true", help="only redraw and rewrite from OUT/tradeoffs.json")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.replot:
        rows = json.load(open(os.path.join(a.out, "tradeoffs.json")))["runs"]
    else:
        jobs = [(case, name, change) for case in ("bevameter", "bekker", "pull") for name, _, change in SETTINGS]
        jobs.append(("pull", "reference", REFERENCE_PULL))
        # A setting that does not apply to a case gives the same scene as another: run it once.
        first, same = {}, {}
        for case, name, change in jobs:
            key = (case, scene_key(case_scene(case, change)))
            if key in first:
                same[(case, name)] = first[key]
            else:
                first[key] = name
        unique = [j for j in jobs if (j[0], j[1]) not in same]
        done = {}
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            futures = [pool.submit(run_best, a.scm, c, n, ch, a.out, a.repeat) for c, n, ch in unique]
            for i, f in enumerate(futures):
                r = f.result()
                done[(r["case"], r["setting"])] = r
                if sys.stderr.isatty():
                    print(f"\r{i + 1}/{len(unique)} runs", end="", file=sys.stderr, flush=True)
        if sys.stderr.isatty():
            print(file=sys.stderr)
        rows = []
        for case, name, _ in jobs:
            r = dict(done[(case, same.get((case, name), name))])
            r["setting"] = name
            rows.append(r)
        ref = next(r for r in rows if r["case"] == "pull" and r["setting"] == "reference")
        for r in rows:
            if r["case"] == "pull":
                r["reference"] = ref["value"]
                r["error"] = r["value"] / ref["value"] - 1.0
        keys = ["case", "setting", "cost", "us_per_step", "value", "reference", "error", "quantity"]
        with open(os.path.join(a.out, "tradeoffs.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(keys + ["warnings"])
            for r in rows:
                w.writerow([r[k] for k in keys] + [len(r["warnings"])])
        json.dump({"runs": rows}, open(os.path.join(a.out, "tradeoffs.json"), "w"), indent=1)
    png = os.path.join(a.out, "tradeoffs.png")
    drawn = plot(rows, png)
    if a.doc:
        image = "img/tradeoffs.png"
        if drawn:
            import shutil
            shutil.copy(png, os.path.join(os.path.dirname(os.path.abspath(a.doc)), image))
        doc(rows, a.doc, image)
    for r in rows:
        print(f"{r['case']:10s} {r['setting']:20s} {r['cost']:8.0f} ms/s {r['us_per_step']:8.0f} us  {100 * r['error']:+7.2f} %"
              + ("  (warned)" if r["warnings"] else ""))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Markdown table from scm_bench JSON output (--benchmark_out=FILE --benchmark_out_format=json).

Per case: median over the clean repetitions, at 1 and 2 threads side by side. A repetition
is clean when its other_cpu counter (cores used by other processes during the run) is at
most --max-other. Where a case has none, a repetition at T threads that still had its T
cores to itself (other_cpu <= --cpus - T + --max-other: on 2 cores, a 1-thread run beside one
busy process) stands in, marked with a dagger: such figures can read up to
~40 % low (use --strict to rerun those cases instead).
Repetitions of one case are pooled over all files given, so reruns of the noisy cases can be
passed after the full run. Cases with no clean repetition are listed at the end (rerun them).

  python3 bench/summarize.py run.json [rerun.json ...] [--strict] [--dirty-filter FILE]
"""
import argparse
import json
import re
import statistics

PRIMARY = {  # family -> throughput counter shown
    "BM_Footprint": "nodes/s",
    "BM_NodeRays": "rays/s",
    "BM_RayPackets": "rays/s",
    "BM_RaySingle": "rays/s",
    "BM_CentralityMoments": "nodes/s",
    "BM_CentralityPairwise": "nodes/s",
    "BM_ContactForces": "nodes/s",
    "BM_ContactStage": "nodes/s",
    "BM_Step": "steps/s",
}
INFO = ["win_nodes", "fp_nodes", "rays", "m", "tris", "hit_frac", "Fz_N", "area_m2"]
METHOD = {"0": "columns", "1": "rays", "2": "subcell"}
SHAPE = {"0": "probe 0.30", "1": "wheel"}


def si(x):
    for scale, unit in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(x) >= scale:
            return f"{x / scale:.3g} {unit}"
    return f"{x:.3g}"


def duration(t, unit):
    us = t * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]
    return f"{us:.3g} us" if us < 1000 else f"{us / 1000:.3g} ms"


def case_name(run_name):
    family, *args = run_name.replace("/real_time", "").split("/")
    kv = dict(a.split(":", 1) for a in args if ":" in a)
    threads = kv.pop("threads", "1")
    parts = []
    for k, v in kv.items():
        if k == "method":
            parts.append(METHOD.get(v, v))
        elif k == "shape":
            parts.append(SHAPE.get(v, v))
        elif k in ("d_um", "grid_um"):
            parts.append(f"d={int(v) / 1000:g} mm")
        elif k == "ktris":
            parts.append(f"{v}k tris")
        elif k == "knodes":
            parts.append(f"~{v}k nodes")
        else:
            parts.append(f"{k}={v}")
    return family, ", ".join(parts), int(threads)


def sort_key(run_name):
    family, *args = run_name.replace("/real_time", "").split("/")
    fam = list(PRIMARY).index(family) if family in PRIMARY else len(PRIMARY)
    values = [int(a.split(":", 1)[1]) for a in args if ":" in a and not a.startswith("threads:")]
    # Footprint: shape, method, then d (the table reads by method, finest grid first).
    if family == "BM_Footprint" and len(values) == 3:
        values = [values[0], values[2], values[1]]
    if family == "BM_Step" and len(values) == 2:
        values = [values[1], values[0]]
    return (fam, values)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="+")
    ap.add_argument("--max-other", type=float, default=0.1)
    ap.add_argument("--cpus", type=int, default=2)
    ap.add_argument("--strict", action="store_true", help="no dagger fallback: such cases count as unclean")
    ap.add_argument("--dirty-filter", help="write a --benchmark_filter regex of the unclean cases here")
    args = ap.parse_args()

    runs = {}
    for fn in args.files:
        for b in json.load(open(fn))["benchmarks"]:
            if b.get("run_type") != "aggregate":
                runs.setdefault(b["run_name"], []).append(b)

    table, dirty, order = {}, [], {}
    for name, reps in runs.items():
        family, case, threads = case_name(name)
        clean = [r for r in reps if r.get("other_cpu", 0.0) <= args.max_other]
        mark = ""
        if not clean and args.strict:
            dirty.append(name)
            continue
        if not clean:
            allowed = max(0.0, args.cpus - threads) + args.max_other
            clean = [r for r in reps if r.get("other_cpu", 0.0) <= allowed]
            mark = " †"
        if not clean:
            dirty.append(name)
            continue
        key = PRIMARY.get(family, "items_per_second")
        if key not in clean[0]:  # a benchmark with no rate counter: compare its time alone
            key = None
        cell = {
            "rate": statistics.median(r[key] for r in clean) if key else None,
            "time": statistics.median(r["real_time"] for r in clean),
            "unit": clean[0]["time_unit"],
            "n": f"{len(clean)}/{len(reps)}",
            "info": {k: clean[0][k] for k in INFO if k in clean[0]},
            "key": key,
            "mark": mark,
        }
        table.setdefault((family, case), {})[threads] = cell
        order[(family, case)] = sort_key(name)

    family_now = None
    for (family, case), cells in sorted(table.items(), key=lambda kv: order[kv[0]]):
        if family != family_now:
            key = next(iter(cells.values()))["key"] or "time per iteration"
            print(f"\n**{family}** ({key}, median of clean repetitions)\n")
            print(f"| case | 1 thread | 2 threads | 2T/1T | time/iter 1T, 2T | clean reps | notes |")
            print("|---|---|---|---|---|---|---|")
            family_now = family
        one, two = cells.get(1), cells.get(2)
        if one and two:
            speed = f"{two['rate'] / one['rate']:.2f}" if one["key"] else f"{one['time'] / two['time']:.2f}"
        else:
            speed = ""
        rate = lambda c: (si(c["rate"]) + "/s" if c["key"] else "–") + c["mark"] if c else ""
        times = ", ".join(duration(c["time"], c["unit"]) for c in (one, two) if c)
        reps = ", ".join(c["n"] for c in (one, two) if c)
        info = (one or two)["info"]
        notes = " ".join(f"{k}={si(v) if isinstance(v, (int, float)) and abs(v) >= 1000 else f'{v:.4g}'}"
                         for k, v in info.items())
        print(f"| {case} | {rate(one)} | {rate(two)} | {speed} | {times} | {reps} | {notes} |")
    if dirty:
        print("\nNo clean repetition: rerun these:")
        for name in dirty:
            print("  " + name)
    if args.dirty_filter:
        with open(args.dirty_filter, "w") as out:
            out.write("|".join("^" + re.escape(n) + "$" for n in dirty))


if __name__ == "__main__":
    main()
